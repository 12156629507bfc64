//! Files a run writes: `timeseries.csv` (one row per control step, units in the header) and
//! `summary.json`.

use crate::runner::{RunOutput, Sample};
use std::io::Write;
use std::path::Path;

/// A column: header (name and unit) and how to read it from a sample.
type Column = (&'static str, fn(&Sample) -> f64);

macro_rules! vec3_columns {
    ($name:literal, $unit:literal, $s:ident => $e:expr) => {
        [
            (
                concat!($name, "_x_", $unit),
                (|$s: &Sample| $e.x) as fn(&Sample) -> f64,
            ),
            (
                concat!($name, "_y_", $unit),
                (|$s: &Sample| $e.y) as fn(&Sample) -> f64,
            ),
            (
                concat!($name, "_z_", $unit),
                (|$s: &Sample| $e.z) as fn(&Sample) -> f64,
            ),
        ]
    };
}

/// Every CSV column, in order. Frame: the paper's (`e3` down).
pub fn columns() -> Vec<Column> {
    let mut c: Vec<Column> = vec![("t_s", |s| s.t)];
    c.extend(vec3_columns!("p_d", "m", s => s.p_d));
    c.extend(vec3_columns!("p_load", "m", s => s.p_l));
    c.extend(vec3_columns!("v_load", "m_s", s => s.v_l));
    c.extend(vec3_columns!("p_quad", "m", s => s.p_q));
    c.extend(vec3_columns!("p_quad_desired", "m", s => s.p_q_desired));
    c.extend(vec3_columns!("e_p", "m", s => s.diagnostics.e_p));
    c.push(("load_error_m", |s| s.load_error));
    c.push(("quad_error_m", |s| s.quad_error));
    c.extend(vec3_columns!("n", "1", s => s.diagnostics.n));
    c.extend(vec3_columns!("n_d", "1", s => s.diagnostics.n_d));
    c.extend(vec3_columns!("omega", "rad_s", s => s.diagnostics.omega));
    c.push(("cable_angle_deg", |s| s.cable_angle_deg));
    c.push(("cable_rate_deg_s", |s| s.cable_rate_deg_s));
    c.push(("thrust_n", |s| s.command.thrust));
    c.extend(vec3_columns!("body_rate", "rad_s", s => s.command.body_rates));
    c.extend(vec3_columns!("delta_l_hat", "m_s2", s => s.diagnostics.delta_l_hat));
    c.extend(vec3_columns!("delta_c_hat", "rad_s2", s => s.diagnostics.delta_c_hat));
    c.push(("t_x_n", |s| s.diagnostics.t_x));
    c.extend(vec3_columns!("e_r", "1", s => s.diagnostics.e_r));
    c.extend(vec3_columns!("d_load", "n", s => s.forces.load));
    c.extend(vec3_columns!("d_quad", "n", s => s.forces.quad));
    c.extend(vec3_columns!("delta_l_external", "m_s2", s => s.delta_l_external));
    c.extend(vec3_columns!("delta_c_external", "rad_s2", s => s.delta_c_external));
    c.push(("tension_n", |s| s.tension));
    c.push(("feasibility_p", |s| s.feasibility_p));
    c
}

pub fn write_timeseries(path: &Path, samples: &[Sample]) -> std::io::Result<()> {
    let cols = columns();
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    let header: Vec<&str> = cols.iter().map(|c| c.0).collect();
    writeln!(w, "{}", header.join(","))?;
    for s in samples {
        for (i, (_, f)) in cols.iter().enumerate() {
            if i > 0 {
                w.write_all(b",")?;
            }
            write!(w, "{}", f(s))?;
        }
        w.write_all(b"\n")?;
    }
    w.flush()
}

/// Write `timeseries.csv` and `summary.json` into `dir` (created if missing).
pub fn write_run(dir: &Path, out: &RunOutput) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    write_timeseries(&dir.join("timeseries.csv"), &out.samples)?;
    let json = serde_json::to_string_pretty(&out.summary).map_err(std::io::Error::other)?;
    std::fs::write(dir.join("summary.json"), json + "\n")
}
