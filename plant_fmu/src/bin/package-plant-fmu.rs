//! Package the plant FMU:
//!
//! ```text
//! package-plant-fmu OUT_FMU --mujoco LIBMUJOCO --add-binary TARGET LIB [...]
//! package-plant-fmu --into EXISTING_FMU --add-binary TARGET LIB [...]
//! ```
//!
//! `--mujoco` is the MuJoCo library the Linux binary loads through its `$ORIGIN` run path; it
//! goes into `binaries/linux64/` beside it. Run by `make fmu`.

use qsls_fmi::package::{FmuFiles, PackageArgs, add_binaries, write_fmu};
use qsls_plant_fmu::description::{
    MODEL_IDENTIFIER, MUJOCO_LIBRARY, documentation_html, model_description,
};
use std::path::Path;
use std::process::ExitCode;

const USAGE: &str = "usage: package-plant-fmu OUT_FMU --mujoco LIBMUJOCO --add-binary TARGET LIB [...]\n       package-plant-fmu --into EXISTING_FMU --add-binary TARGET LIB [...]";

fn run(args: &[String]) -> Result<(), String> {
    let a = PackageArgs::parse(args, &["mujoco"], USAGE)?;
    let binaries = a.binaries();
    match (&a.out, &a.into) {
        (Some(out), _) => {
            let mujoco = a
                .extra("mujoco")
                .ok_or_else(|| format!("--mujoco LIBMUJOCO is needed\n{USAGE}"))?;
            write_fmu(
                Path::new(out),
                &FmuFiles {
                    identifier: MODEL_IDENTIFIER,
                    binaries: &binaries,
                    model_description: model_description(),
                    documentation_html: &documentation_html(),
                    extra_linux64: &[(MUJOCO_LIBRARY, Path::new(mujoco))],
                },
            )?;
            println!("wrote {out}");
        }
        (None, Some(into)) => {
            add_binaries(Path::new(into), &binaries)?;
            println!("updated {into}");
        }
        (None, None) => unreachable!("PackageArgs::parse requires one"),
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
