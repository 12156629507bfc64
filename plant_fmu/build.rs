//! The plant FMU's library finds `libmujoco.so.3.17.0` beside itself, in the FMU's
//! `binaries/linux64/`: an `$ORIGIN` run path and nothing else, so no file outside the FMU is
//! needed. (This package's tests, which link the plants themselves, get an rpath to the folder
//! mujoco-rs links from, MUJOCO_DYNAMIC_LINK_DIR in .cargo/config.toml.)
fn main() {
    println!("cargo::rustc-cdylib-link-arg=-Wl,-rpath,$ORIGIN");
    println!("cargo::rustc-cdylib-link-arg=-Wl,--disable-new-dtags");
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    if let Ok(dir) = std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        println!("cargo::rustc-link-arg-tests=-Wl,-rpath,{dir}");
        println!("cargo::rustc-link-arg-bins=-Wl,-rpath,{dir}");
    }
}
