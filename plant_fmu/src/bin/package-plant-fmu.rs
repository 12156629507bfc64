//! `package-plant-fmu SO_PATH LIBMUJOCO OUT_FMU`: zip the built plant library, the MuJoCo
//! library it loads through its `$ORIGIN` run path, the generated `modelDescription.xml` and
//! `documentation/index.html` into `QslsPlant.fmu`. Run by `make fmu`.

use qsls_fmi::package::{FmuFiles, write_fmu};
use qsls_plant_fmu::description::{
    MODEL_IDENTIFIER, MUJOCO_LIBRARY, documentation_html, model_description,
};
use std::path::Path;
use std::process::ExitCode;

fn run(args: &[String]) -> Result<(), String> {
    let [so, mujoco, out] = args else {
        return Err("usage: package-plant-fmu SO_PATH LIBMUJOCO OUT_FMU".into());
    };
    write_fmu(
        Path::new(out),
        &FmuFiles {
            identifier: MODEL_IDENTIFIER,
            library: Path::new(so),
            model_description: model_description(),
            documentation_html: &documentation_html(),
            extra_binaries: &[(MUJOCO_LIBRARY, Path::new(mujoco))],
        },
    )?;
    println!("wrote {out}");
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
