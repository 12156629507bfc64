//! Embeds every `scenarios/*.json` into the binary, so `qsls run <name>` works from any folder;
//! gives the binaries, tests and benchmarks an rpath to the MuJoCo library (the folder mujoco-rs
//! links from, MUJOCO_DYNAMIC_LINK_DIR in .cargo/config.toml).
use std::{env, fs, path::Path};

fn main() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    if let Ok(dir) = env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        println!("cargo::rustc-link-arg=-Wl,-rpath,{dir}");
    }
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    println!("cargo::rerun-if-changed={}", dir.display());
    let mut entries: Vec<_> = fs::read_dir(&dir)
        .expect("scenarios/ folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    entries.sort();
    let mut code = String::from("pub const BUILTIN: &[(&str, &str)] = &[\n");
    for p in &entries {
        println!("cargo::rerun-if-changed={}", p.display());
        let name = p.file_stem().unwrap().to_string_lossy();
        code += &format!(
            "    ({name:?}, include_str!({:?})),\n",
            p.display().to_string()
        );
    }
    code += "];\n";
    fs::write(
        Path::new(&env::var("OUT_DIR").unwrap()).join("scenarios.rs"),
        code,
    )
    .unwrap();
}
