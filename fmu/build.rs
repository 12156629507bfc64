//! The FMU's tests and benchmarks link the `qsls` simulator (and so MuJoCo): give them an rpath
//! to the MuJoCo library. The cdylib itself does not use MuJoCo and gets nothing.
fn main() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    if let Ok(dir) = std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        println!("cargo::rustc-link-arg-tests=-Wl,-rpath,{dir}");
        println!("cargo::rustc-link-arg-benches=-Wl,-rpath,{dir}");
    }
}
