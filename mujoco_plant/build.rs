//! The MuJoCo library lives in the folder mujoco-rs links from (MUJOCO_DYNAMIC_LINK_DIR, set in
//! .cargo/config.toml); give this package's tests an rpath to it so they run without
//! LD_LIBRARY_PATH.
fn main() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    if let Ok(dir) = std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        println!("cargo::rustc-link-arg-tests=-Wl,-rpath,{dir}");
    }
}
