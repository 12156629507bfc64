//! Zip a built FMU library, its `modelDescription.xml`, its documentation and any libraries it
//! needs beside it into a `.fmu`.

use std::io::Write;
use std::path::Path;
use zip::write::SimpleFileOptions;

/// What goes into one `.fmu`.
pub struct FmuFiles<'a> {
    /// The model identifier (`binaries/linux64/<identifier>.so`).
    pub identifier: &'a str,
    /// The built library.
    pub library: &'a Path,
    pub model_description: &'a str,
    pub documentation_html: &'a str,
    /// Further files for `binaries/linux64/`, by the name they get there (e.g. the MuJoCo
    /// library the plant FMU loads through its `$ORIGIN` rpath).
    pub extra_binaries: &'a [(&'a str, &'a Path)],
}

/// Write the `.fmu` at `out`; an error names the file that could not be read or written.
pub fn write_fmu(out: &Path, f: &FmuFiles) -> Result<(), String> {
    let read = |p: &Path| std::fs::read(p).map_err(|e| format!("cannot read {}: {e}", p.display()));
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        (
            "modelDescription.xml".into(),
            f.model_description.as_bytes().to_vec(),
        ),
        (
            format!("binaries/linux64/{}.so", f.identifier),
            read(f.library)
                .map_err(|e| format!("{e} (build it with `cargo build --release --workspace`)"))?,
        ),
        (
            "documentation/index.html".into(),
            f.documentation_html.as_bytes().to_vec(),
        ),
    ];
    for (name, path) in f.extra_binaries {
        entries.push((format!("binaries/linux64/{name}"), read(path)?));
    }
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let file =
        std::fs::File::create(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o755);
    for (name, data) in entries {
        zip.start_file(name.as_str(), opts)
            .map_err(|e| e.to_string())?;
        zip.write_all(&data).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(())
}
