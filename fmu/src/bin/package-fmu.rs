//! `package-fmu SO_PATH OUT_FMU [DESCRIPTION_COPY]`: zip the built library, the generated
//! `modelDescription.xml` and `documentation/index.html` into an FMU; optionally also write the
//! description to DESCRIPTION_COPY (the committed top-level copy). Run by `make fmu`.

use qsls_fmi::package::{FmuFiles, write_fmu};
use qsls_fmu::description::{MODEL_IDENTIFIER, documentation_html, model_description};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

fn run(args: &[String]) -> Result<(), String> {
    let [so, out, rest @ ..] = args else {
        return Err("usage: package-fmu SO_PATH OUT_FMU [DESCRIPTION_COPY]".into());
    };
    let xml = model_description();
    if let Some(copy) = rest.first() {
        std::fs::write(copy, xml).map_err(|e| format!("cannot write {copy}: {e}"))?;
    }
    let out = PathBuf::from(out);
    write_fmu(
        &out,
        &FmuFiles {
            identifier: MODEL_IDENTIFIER,
            library: Path::new(so),
            model_description: xml,
            documentation_html: &documentation_html(),
            extra_binaries: &[],
        },
    )?;
    println!("wrote {}", out.display());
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
