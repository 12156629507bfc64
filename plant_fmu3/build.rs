//! As the FMI 2 plant FMU's library: `libmujoco.so.3.17.0` is found beside the library, in the
//! FMU's `binaries/x86_64-linux/`, through an `$ORIGIN` run path and nothing else.
fn main() {
    println!("cargo::rustc-cdylib-link-arg=-Wl,-rpath,$ORIGIN");
    println!("cargo::rustc-cdylib-link-arg=-Wl,--disable-new-dtags");
}
