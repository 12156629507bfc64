//! `package-fmu SO_PATH OUT_FMU [DESCRIPTION_COPY]`: zip the built library, the generated
//! `modelDescription.xml` and `documentation/index.html` into an FMU; optionally also write the
//! description to DESCRIPTION_COPY (the committed top-level copy). Run by `make fmu`.

use qsls_fmu::description::{MODEL_IDENTIFIER, documentation_html, model_description};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use zip::write::SimpleFileOptions;

fn run(args: &[String]) -> Result<(), String> {
    let [so, out, rest @ ..] = args else {
        return Err("usage: package-fmu SO_PATH OUT_FMU [DESCRIPTION_COPY]".into());
    };
    let binary = std::fs::read(so).map_err(|e| format!("cannot read the FMU library {so}: {e} (build it with `cargo build --release -p qsls-fmu`)"))?;
    let xml = model_description();
    if let Some(copy) = rest.first() {
        std::fs::write(copy, &xml).map_err(|e| format!("cannot write {copy}: {e}"))?;
    }
    let out = PathBuf::from(out);
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let file =
        std::fs::File::create(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), xml.as_bytes()),
        (format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), &binary),
        (
            "documentation/index.html".into(),
            documentation_html().into_bytes().leak(),
        ),
    ];
    for (name, data) in entries {
        zip.start_file(name.as_str(), opts)
            .map_err(|e| e.to_string())?;
        zip.write_all(data).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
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
