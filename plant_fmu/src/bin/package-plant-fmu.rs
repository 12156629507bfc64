//! Package the plant FMU:
//!
//! ```text
//! package-plant-fmu OUT_FMU --mujoco LIBMUJOCO --add-binary TARGET LIB [...]
//! package-plant-fmu --into EXISTING_FMU --add-binary TARGET LIB [...]
//! ```
//!
//! `--mujoco` is the MuJoCo library the Linux binary loads through its `$ORIGIN` run path; it
//! goes into `binaries/linux64/` beside it. Run by `make fmu`.

use qsls_fmi::model::FmuModel;
use qsls_fmi::package::{PackageArgs, main_with, package};
use qsls_plant_fmu::description::{MODEL_IDENTIFIER, MUJOCO_LIBRARY};
use qsls_plant_fmu::model::PlantModel;
use std::path::Path;
use std::process::ExitCode;

const USAGE: &str = "usage: package-plant-fmu OUT_FMU [--fmi3] --mujoco LIBMUJOCO --add-binary TARGET LIB [...]\n       package-plant-fmu --into EXISTING_FMU --add-binary TARGET LIB [...]";

fn run(args: &[String]) -> Result<(), String> {
    let a = PackageArgs::parse(args, &["mujoco"], USAGE)?;
    let mujoco = match (&a.out, a.extra("mujoco")) {
        (Some(_), None) => return Err(format!("--mujoco LIBMUJOCO is needed\n{USAGE}")),
        (_, m) => m.map(Path::new),
    };
    let extra: Vec<(&str, &Path)> = mujoco.map(|m| (MUJOCO_LIBRARY, m)).into_iter().collect();
    // `--fmi3`: the FMI 3.0 FMU (its library is the `qsls-plant-fmu3` crate's)
    let xml = if a.fmi3 {
        PlantModel::model_description3()
    } else {
        PlantModel::model_description()
    };
    println!(
        "{}",
        package(
            &a,
            MODEL_IDENTIFIER,
            xml,
            &PlantModel::documentation_html(),
            &extra
        )?
    );
    Ok(())
}

fn main() -> ExitCode {
    main_with(run)
}
