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

use qsls_fmi::package::{FmuFiles, PackageArgs, add_binaries, write_fmu};
use qsls_fmu::description::{MODEL_IDENTIFIER, documentation_html, model_description};
use std::path::Path;
use std::process::ExitCode;

const USAGE: &str = "usage: package-fmu OUT_FMU [--description-copy PATH] --add-binary TARGET LIB [...]\n       package-fmu --into EXISTING_FMU --add-binary TARGET LIB [...]";

fn run(args: &[String]) -> Result<(), String> {
    let a = PackageArgs::parse(args, &[], USAGE)?;
    let xml = model_description();
    if let Some(copy) = &a.description_copy {
        std::fs::write(copy, xml).map_err(|e| format!("cannot write {copy}: {e}"))?;
    }
    let binaries = a.binaries();
    match (&a.out, &a.into) {
        (Some(out), _) => {
            write_fmu(
                Path::new(out),
                &FmuFiles {
                    identifier: MODEL_IDENTIFIER,
                    binaries: &binaries,
                    model_description: xml,
                    documentation_html: &documentation_html(),
                    extra_linux64: &[],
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
