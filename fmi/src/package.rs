//! Zip FMU libraries built for one or several platforms, the `modelDescription.xml`, the
//! documentation and any libraries a binary needs beside it into a `.fmu`; or add a platform's
//! binary to an existing `.fmu` built elsewhere.

use crate::instance::Standard;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;

/// Why an FMU could not be packaged. Every message names the file or the argument.
#[derive(Debug, thiserror::Error)]
pub enum PackageError {
    #[error("unknown target '{target}': no FMI platform folder for it (known: {known})")]
    UnknownTarget { target: String, known: String },
    /// A file that could not be read, created or opened (`what`).
    #[error("cannot {what} {path}: {source}")]
    Io {
        what: &'static str,
        path: PathBuf,
        source: std::io::Error,
    },
    /// The zip archive `path` could not be read or written.
    #[error("{path}: {source}")]
    Zip {
        path: PathBuf,
        source: zip::result::ZipError,
    },
    #[error("two libraries for the platform {folder}")]
    TwoLibraries { folder: &'static str },
    #[error("no library to package (give at least one)")]
    NoLibrary,
    /// An existing `.fmu` without the `modelDescription.xml` or identifier it needs.
    #[error("{0}")]
    NotAnFmu(String),
    /// A packager's command line it cannot follow; the message ends with the usage.
    #[error("{0}")]
    Usage(String),
}

/// The packagers' own `run` functions return their errors as text.
impl From<PackageError> for String {
    fn from(e: PackageError) -> String {
        e.to_string()
    }
}

fn io(what: &'static str, path: &Path) -> impl FnOnce(std::io::Error) -> PackageError {
    let path = path.to_path_buf();
    move |source| PackageError::Io { what, path, source }
}

fn zip_error(path: &Path) -> impl Fn(zip::result::ZipError) -> PackageError {
    let path = path.to_path_buf();
    move |source| PackageError::Zip {
        path: path.clone(),
        source,
    }
}

/// The FMI 2.0 platform folder (`binaries/<folder>/`, as fmpy names them) and the library
/// extension of a Rust target triple; cargo-zigbuild's glibc suffix (`.2.17`) is allowed.
pub fn platform(target: &str) -> Result<(&'static str, &'static str), PackageError> {
    let triple = target.split('.').next().unwrap_or(target);
    let known: [(&str, &str, &str); 7] = [
        ("x86_64-unknown-linux-gnu", "linux64", "so"),
        ("aarch64-unknown-linux-gnu", "aarch64-linux", "so"),
        ("x86_64-pc-windows-msvc", "win64", "dll"),
        ("x86_64-pc-windows-gnu", "win64", "dll"),
        ("x86_64-apple-darwin", "darwin64", "dylib"),
        ("aarch64-apple-darwin", "aarch64-darwin", "dylib"),
        ("i686-pc-windows-msvc", "win32", "dll"),
    ];
    known
        .iter()
        .find(|(t, _, _)| *t == triple)
        .map(|(_, folder, ext)| (*folder, *ext))
        .ok_or_else(|| {
            let names: Vec<&str> = known.iter().map(|k| k.0).collect();
            PackageError::UnknownTarget {
                target: target.to_string(),
                known: names.join(", "),
            }
        })
}

/// The FMI 3.0 platform folder (`binaries/<arch>-<os>/`, FMI 3.0 2.5.1.1) and the library
/// extension of a Rust target triple.
pub fn platform3(target: &str) -> Result<(&'static str, &'static str), PackageError> {
    let (folder2, ext) = platform(target)?;
    let folder = match folder2 {
        "linux64" => "x86_64-linux",
        "aarch64-linux" => "aarch64-linux",
        "win64" => "x86_64-windows",
        "win32" => "x86-windows",
        "darwin64" => "x86_64-darwin",
        "aarch64-darwin" => "aarch64-darwin",
        other => other,
    };
    Ok((folder, ext))
}

/// The platform folder and extension of `target` for a `.fmu` of `standard`.
pub fn platform_for(
    standard: Standard,
    target: &str,
) -> Result<(&'static str, &'static str), PackageError> {
    match standard {
        Standard::Fmi2 => platform(target),
        Standard::Fmi3 => platform3(target),
    }
}

/// A library for one platform: the target it was built for and the file.
pub struct Binary<'a> {
    pub target: &'a str,
    pub library: &'a Path,
}

/// What goes into one `.fmu`.
pub struct FmuFiles<'a> {
    /// The model identifier (`binaries/<platform>/<identifier>.<ext>`).
    pub identifier: &'a str,
    /// The libraries, one per platform.
    pub binaries: &'a [Binary<'a>],
    pub model_description: &'a str,
    pub documentation_html: &'a str,
    /// Further files for the Linux binary's folder (`binaries/linux64/`, FMI 3's
    /// `binaries/x86_64-linux/`), by the name they get there (e.g. the MuJoCo library the plant
    /// FMU loads through its `$ORIGIN` run path).
    pub extra_linux64: &'a [(&'a str, &'a Path)],
    /// Which standard's `.fmu` (its platform folders).
    pub standard: Standard,
}

fn read(p: &Path) -> Result<Vec<u8>, PackageError> {
    std::fs::read(p).map_err(io("read", p))
}

/// The entries for the binaries: `binaries/<platform>/<identifier>.<ext>`; an error for an
/// unknown target or two libraries for one platform.
fn binary_entries(
    standard: Standard,
    identifier: &str,
    binaries: &[Binary],
) -> Result<Vec<(String, Vec<u8>)>, PackageError> {
    let mut out: Vec<(String, Vec<u8>)> = Vec::new();
    for b in binaries {
        let (folder, ext) = platform_for(standard, b.target)?;
        let name = format!("binaries/{folder}/{identifier}.{ext}");
        if out.iter().any(|(n, _)| *n == name) {
            return Err(PackageError::TwoLibraries { folder });
        }
        out.push((name, read(b.library)?));
    }
    Ok(out)
}

/// Zip `entries` (name, bytes) into `out`, creating its folder.
pub fn write_zip(out: &Path, entries: Vec<(String, Vec<u8>)>) -> Result<(), PackageError> {
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(io("create", dir))?;
    }
    let file = std::fs::File::create(out).map_err(io("create", out))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o755);
    for (name, data) in entries {
        zip.start_file(name.as_str(), opts)
            .map_err(zip_error(out))?;
        zip.write_all(&data).map_err(io("write", out))?;
    }
    zip.finish().map_err(zip_error(out))?;
    Ok(())
}

/// Write the `.fmu` at `out`; an error names the file that could not be read or written.
pub fn write_fmu(out: &Path, f: &FmuFiles) -> Result<(), PackageError> {
    if f.binaries.is_empty() {
        return Err(PackageError::NoLibrary);
    }
    let mut entries: Vec<(String, Vec<u8>)> = vec![(
        "modelDescription.xml".into(),
        f.model_description.as_bytes().to_vec(),
    )];
    entries.extend(binary_entries(f.standard, f.identifier, f.binaries)?);
    let linux = platform_for(f.standard, "x86_64-unknown-linux-gnu")?.0;
    for (name, path) in f.extra_linux64 {
        entries.push((format!("binaries/{linux}/{name}"), read(path)?));
    }
    entries.push((
        "documentation/index.html".into(),
        f.documentation_html.as_bytes().to_vec(),
    ));
    write_zip(out, entries)
}

/// Add (or replace) platform binaries in the existing `.fmu` at `fmu`, keeping everything else:
/// how a binary built on another machine joins the others. The identifier is read from the
/// FMU's `modelDescription.xml`.
pub fn add_binaries(fmu: &Path, binaries: &[Binary]) -> Result<(), PackageError> {
    let file = std::fs::File::open(fmu).map_err(io("open", fmu))?;
    let mut zip = zip::ZipArchive::new(file).map_err(zip_error(fmu))?;
    let mut entries: Vec<(String, Vec<u8>)> = Vec::new();
    for i in 0..zip.len() {
        let mut e = zip.by_index(i).map_err(zip_error(fmu))?;
        let mut data = Vec::new();
        e.read_to_end(&mut data).map_err(io("read", fmu))?;
        entries.push((e.name().to_string(), data));
    }
    let xml = entries
        .iter()
        .find(|(n, _)| n == "modelDescription.xml")
        .map(|(_, d)| String::from_utf8_lossy(d).to_string())
        .ok_or_else(|| {
            PackageError::NotAnFmu(format!("{} has no modelDescription.xml", fmu.display()))
        })?;
    let key = "modelIdentifier=\"";
    let at = xml.find(key).ok_or_else(|| {
        PackageError::NotAnFmu(format!(
            "{}: no modelIdentifier in its modelDescription.xml",
            fmu.display()
        ))
    })? + key.len();
    let identifier = xml[at..at + xml[at..].find('"').unwrap_or(0)].to_string();
    let standard = if xml.contains(r#"fmiVersion="3.0""#) {
        Standard::Fmi3
    } else {
        Standard::Fmi2
    };
    for (name, data) in binary_entries(standard, &identifier, binaries)? {
        entries.retain(|(n, _)| *n != name);
        entries.push((name, data));
    }
    write_zip(fmu, entries)
}

/// The command line both packagers take:
///
/// ```text
/// package-fmu OUT_FMU [--description-copy PATH] --add-binary TARGET LIB [--add-binary TARGET LIB ...]
/// package-fmu --into EXISTING_FMU --add-binary TARGET LIB [...]
/// ```
#[derive(Debug, Default, PartialEq)]
pub struct PackageArgs {
    /// A new `.fmu` to write.
    pub out: Option<String>,
    /// An existing `.fmu` to add the binaries to.
    pub into: Option<String>,
    /// Where to write a copy of `modelDescription.xml` (the committed one).
    pub description_copy: Option<String>,
    /// `(target, library)` pairs.
    pub binaries: Vec<(String, String)>,
    /// Options a packager adds (e.g. `--mujoco LIB`), by name.
    pub extra: Vec<(String, String)>,
    /// `--fmi3`: an FMI 3.0 `.fmu` (its description and platform folders).
    pub fmi3: bool,
}

impl PackageArgs {
    /// Parse `args`; `extra` names the further `--option VALUE`s this packager takes.
    pub fn parse(args: &[String], extra: &[&str], usage: &str) -> Result<Self, PackageError> {
        Self::parse_text(args, extra, usage).map_err(PackageError::Usage)
    }

    fn parse_text(args: &[String], extra: &[&str], usage: &str) -> Result<Self, String> {
        let mut a = PackageArgs::default();
        let mut it = args.iter();
        while let Some(arg) = it.next() {
            let mut value = |what: &str| {
                it.next()
                    .cloned()
                    .ok_or_else(|| format!("{arg} needs {what}\n{usage}"))
            };
            match arg.as_str() {
                "--add-binary" => {
                    let target = value("a target and a library")?;
                    let lib = value("a library after the target")?;
                    platform(&target).map_err(|e| e.to_string())?;
                    a.binaries.push((target, lib));
                }
                "--into" => a.into = Some(value("an existing .fmu")?),
                "--fmi3" => a.fmi3 = true,
                "--description-copy" => a.description_copy = Some(value("a path")?),
                opt if opt.starts_with("--") && extra.contains(&&opt[2..]) => {
                    let v = value("a value")?;
                    a.extra.push((opt[2..].to_string(), v));
                }
                opt if opt.starts_with("--") => {
                    return Err(format!("unknown option {opt}\n{usage}"));
                }
                path if a.out.is_none() => a.out = Some(path.to_string()),
                path => return Err(format!("unexpected argument {path}\n{usage}")),
            }
        }
        if a.out.is_some() == a.into.is_some() {
            return Err(format!(
                "give either OUT_FMU or --into EXISTING_FMU\n{usage}"
            ));
        }
        if a.binaries.is_empty() {
            return Err(format!(
                "give at least one --add-binary TARGET LIB\n{usage}"
            ));
        }
        Ok(a)
    }

    /// The binaries as [`Binary`]s.
    pub fn binaries(&self) -> Vec<Binary<'_>> {
        self.binaries
            .iter()
            .map(|(t, l)| Binary {
                target: t,
                library: Path::new(l),
            })
            .collect()
    }

    /// The value of the packager's own option `name`.
    pub fn extra(&self, name: &str) -> Option<&str> {
        self.extra
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }
}

/// What a packager's command line asks, for the FMU `identifier`: write a new `.fmu` with its
/// binaries (and `extra_linux64` beside the Linux one), or add them `--into` an existing one.
/// Returns the line to print.
pub fn package(
    a: &PackageArgs,
    identifier: &str,
    model_description: &str,
    documentation_html: &str,
    extra_linux64: &[(&str, &Path)],
) -> Result<String, PackageError> {
    let binaries = a.binaries();
    match (&a.out, &a.into) {
        (Some(out), _) => {
            write_fmu(
                Path::new(out),
                &FmuFiles {
                    identifier,
                    binaries: &binaries,
                    model_description,
                    documentation_html,
                    extra_linux64,
                    standard: if a.fmi3 {
                        Standard::Fmi3
                    } else {
                        Standard::Fmi2
                    },
                },
            )?;
            Ok(format!("wrote {out}"))
        }
        (None, Some(into)) => {
            add_binaries(Path::new(into), &binaries)?;
            Ok(format!("updated {into}"))
        }
        (None, None) => Err(PackageError::Usage(
            "give either OUT_FMU or --into EXISTING_FMU".into(),
        )),
    }
}

/// The `main` of a packaging tool: run `run` on the arguments; an error is printed and exits 2.
pub fn main_with(run: fn(&[String]) -> Result<(), String>) -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_map_to_fmpys_platform_folders_and_unknown_ones_are_refused() {
        assert_eq!(
            platform("x86_64-unknown-linux-gnu.2.17").unwrap(),
            ("linux64", "so")
        );
        assert_eq!(
            platform("x86_64-pc-windows-msvc").unwrap(),
            ("win64", "dll")
        );
        assert_eq!(
            platform("aarch64-apple-darwin").unwrap(),
            ("aarch64-darwin", "dylib")
        );
        assert_eq!(
            platform("x86_64-apple-darwin").unwrap(),
            ("darwin64", "dylib")
        );
        assert_eq!(
            platform("aarch64-unknown-linux-gnu").unwrap(),
            ("aarch64-linux", "so")
        );
        let e = platform("riscv64gc-unknown-linux-gnu").unwrap_err();
        assert!(matches!(e, PackageError::UnknownTarget { .. }), "{e:?}");
        let e = e.to_string();
        assert!(
            e.contains("unknown target 'riscv64gc-unknown-linux-gnu'")
                && e.contains("x86_64-pc-windows-msvc"),
            "{e}"
        );
    }

    #[test]
    fn the_command_line_needs_an_output_or_an_existing_fmu_and_a_binary() {
        let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        let a = PackageArgs::parse(
            &s(&[
                "out.fmu",
                "--add-binary",
                "x86_64-unknown-linux-gnu",
                "a.so",
            ]),
            &[],
            "u",
        )
        .unwrap();
        assert_eq!(a.out.as_deref(), Some("out.fmu"));
        assert_eq!(
            a.binaries,
            vec![("x86_64-unknown-linux-gnu".to_string(), "a.so".to_string())]
        );
        assert!(
            PackageArgs::parse(&s(&["out.fmu"]), &[], "u")
                .unwrap_err()
                .to_string()
                .contains("--add-binary")
        );
        assert!(
            PackageArgs::parse(
                &s(&["--add-binary", "x86_64-unknown-linux-gnu", "a.so"]),
                &[],
                "u"
            )
            .is_err()
        );
        let e = PackageArgs::parse(
            &s(&["o.fmu", "--add-binary", "sparc-sun-solaris", "a.so"]),
            &[],
            "u",
        )
        .unwrap_err();
        assert!(matches!(e, PackageError::Usage(_)), "{e:?}");
        let e = e.to_string();
        assert!(e.contains("unknown target 'sparc-sun-solaris'"), "{e}");
    }
}
