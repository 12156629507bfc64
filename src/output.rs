//! Files a run writes: `timeseries.csv` (one row per control step, units in the header) and
//! `summary.json`.

pub use crate::columns::{Column, col, columns, columns_of};
use crate::runner::{RunOutput, Sample};
use std::io::Write;
use std::path::Path;

/// Write every `every`-th sample (from the first) as CSV rows, floats in their shortest
/// round-trip form: the fewest digits that read back to the same `f64` (the `zmij` crate;
/// small and large magnitudes with an exponent, e.g. `1.5e-7`, `1e+21`). Through `format!` a
/// row cost ~61,000 instructions, through `ryu` ~21,000, through `zmij` ~14,000.
pub fn write_timeseries(path: &Path, samples: &[Sample], every: usize) -> std::io::Result<()> {
    let cols = columns_of(samples);
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    let header: Vec<&str> = cols.iter().map(|c| c.0.as_str()).collect();
    writeln!(w, "{}", header.join(","))?;
    let mut number = zmij::Buffer::new();
    for s in samples.iter().step_by(every.max(1)) {
        for (i, (_, f)) in cols.iter().enumerate() {
            if i > 0 {
                w.write_all(b",")?;
            }
            w.write_all(number.format(f(s)).as_bytes())?;
        }
        w.write_all(b"\n")?;
    }
    w.flush()
}

/// Write `timeseries.csv` (every `every`-th control step) and `summary.json` into `dir`
/// (created if missing). The summary is over every step whatever `every` is.
pub fn write_run(dir: &Path, out: &RunOutput, every: usize) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    write_timeseries(&dir.join("timeseries.csv"), &out.samples, every)?;
    let json = serde_json::to_string_pretty(&out.summary).map_err(std::io::Error::other)?;
    std::fs::write(dir.join("summary.json"), json + "\n")
}

/// Write `scenario.json` into `dir`: the scenario flown with every default written out, what
/// `qsls animate` rebuilds the scene from.
pub fn write_scenario(dir: &Path, s: &crate::scenario::Scenario) -> std::io::Result<()> {
    let json = serde_json::to_string_pretty(s).map_err(std::io::Error::other)?;
    std::fs::write(dir.join("scenario.json"), json + "\n")
}
