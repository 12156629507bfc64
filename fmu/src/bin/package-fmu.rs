//! Package the controller FMU, for one platform or several:
//!
//! ```text
//! package-fmu OUT_FMU [--description-copy PATH] --add-binary TARGET LIB [--add-binary TARGET LIB ...]
//! package-fmu --into EXISTING_FMU --add-binary TARGET LIB [...]
//! ```
//!
//! TARGET is the Rust target the library was built for (`x86_64-unknown-linux-gnu.2.17`,
//! `x86_64-pc-windows-msvc`, `aarch64-apple-darwin`, ...); it names the FMI platform folder
//! (`linux64`, `win64`, `aarch64-darwin`, ...). `--into` adds a binary built on another machine
//! to an existing `.fmu`. `make fmu` runs the first form; `--description-copy` refreshes the
//! committed top-level `modelDescription.xml`.

use qsls_fmi::model::FmuModel;
use qsls_fmi::package::{PackageArgs, main_with, package};
use qsls_fmu::description::MODEL_IDENTIFIER;
use qsls_fmu::model::Model;
use std::process::ExitCode;

const USAGE: &str = "usage: package-fmu OUT_FMU [--fmi3] [--description-copy PATH] --add-binary TARGET LIB [...]\n       package-fmu --into EXISTING_FMU --add-binary TARGET LIB [...]";

fn run(args: &[String]) -> Result<(), String> {
    let a = PackageArgs::parse(args, &[], USAGE)?;
    // `--fmi3`: the FMI 3.0 FMU (its library is the `qsls-fmu3` crate's)
    let xml = if a.fmi3 {
        Model::model_description3()
    } else {
        Model::model_description()
    };
    if let Some(copy) = &a.description_copy {
        std::fs::write(copy, xml).map_err(|e| format!("cannot write {copy}: {e}"))?;
    }
    println!(
        "{}",
        package(&a, MODEL_IDENTIFIER, xml, &Model::documentation_html(), &[])?
    );
    Ok(())
}

fn main() -> ExitCode {
    main_with(run)
}
