//! Videos of runs: the Python package's `qsls.animate` (MuJoCo's offscreen renderer, headless
//! with Mesa's EGL, encoded by imageio-ffmpeg), run as a child process by `qsls animate`,
//! `qsls run --animate` and `qsls validate --videos`.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The Python that has the `qsls` package: `$QSLS_PYTHON`, else the project's `.venv` beside
/// the `target/` folder this program runs from, else `python3` on the PATH.
pub fn python() -> PathBuf {
    if let Some(p) = std::env::var_os("QSLS_PYTHON") {
        return PathBuf::from(p);
    }
    let venv = std::env::current_exe().ok().and_then(|exe| {
        exe.ancestors()
            .map(|a| a.join(".venv/bin/python"))
            .find(|p| p.exists())
    });
    venv.unwrap_or_else(|| PathBuf::from("python3"))
}

/// `python -m qsls.animate RUN_DIR --out OUT ARGS...`, headless (`MUJOCO_GL=egl` unless the
/// caller set `MUJOCO_GL`). Its exit code: 0 written, 2 bad input or no GL context (named on
/// stderr), anything else a failure.
pub fn command(run_dir: &Path, out: &Path, args: &[String]) -> Command {
    let mut command = Command::new(python());
    if std::env::var_os("MUJOCO_GL").is_none() {
        // set before Python imports mujoco: Mesa's EGL, no display needed
        command.env("MUJOCO_GL", "egl");
    }
    command
        .args(["-m", "qsls.animate"])
        .arg(run_dir)
        .arg("--out")
        .arg(out)
        .args(args);
    command
}

/// What to say when the renderer's Python cannot be started at all.
pub fn no_python(e: &std::io::Error) -> String {
    format!(
        "cannot run {} for the renderer ({e}): run `make setup`, or point QSLS_PYTHON at a \
         Python with the qsls package (pip install ./python)",
        python().display()
    )
}

/// Render quietly (for batches): Ok, or why not (the renderer's last line on stderr).
pub fn render(run_dir: &Path, out: &Path, args: &[String]) -> Result<(), String> {
    let output = command(run_dir, out, args)
        .output()
        .map_err(|e| no_python(&e))?;
    if output.status.success() {
        return Ok(());
    }
    let stderr = String::from_utf8_lossy(&output.stderr);
    let last = stderr
        .lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("no message");
    Err(format!("the renderer failed ({}): {last}", output.status))
}
