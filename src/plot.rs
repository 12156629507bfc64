//! Plots of a run, mirroring the paper's figures, drawn from the columns of `timeseries.csv`
//! (so `qsls plot DIR` re-plots a saved run exactly as `qsls validate` plots a fresh one).

use crate::output::{col, columns_of};
use crate::runner::Sample;
use indicatif::{ProgressBar, ProgressStyle};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// A run's time series: column name (with unit) to values.
#[derive(Clone, Debug, Default)]
pub struct Table {
    pub names: Vec<String>,
    pub cols: Vec<Vec<f64>>,
}

impl Table {
    pub fn from_samples(samples: &[Sample]) -> Self {
        let cols = columns_of(samples);
        Table {
            names: cols.iter().map(|c| c.0.clone()).collect(),
            cols: cols
                .iter()
                .map(|(_, f)| samples.iter().map(f).collect())
                .collect(),
        }
    }

    pub fn read_csv(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let mut lines = text.lines();
        let names: Vec<String> = lines
            .next()
            .ok_or(format!("{} is empty", path.display()))?
            .split(',')
            .map(str::to_string)
            .collect();
        let mut cols = vec![Vec::new(); names.len()];
        for (i, line) in lines.enumerate() {
            for (j, v) in line.split(',').enumerate() {
                let x = v.parse::<f64>().map_err(|_| {
                    format!("{} line {}: '{v}' is not a number", path.display(), i + 2)
                })?;
                cols.get_mut(j)
                    .ok_or(format!(
                        "{} line {}: too many fields",
                        path.display(),
                        i + 2
                    ))?
                    .push(x);
            }
        }
        Ok(Table { names, cols })
    }

    /// Whether the table has the column `name`.
    pub fn has(&self, name: &str) -> bool {
        self.names.iter().any(|n| n == name)
    }

    pub fn col(&self, name: &str) -> Result<&[f64], String> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.cols[i].as_slice())
            .ok_or(format!("no column {name}"))
    }
}

/// A line: label, values, an optional constant drawn dashed (e.g. a mean), and whether it sets
/// the panel's y-range (a reference that spikes, like a strike's force, is drawn clipped).
type Series<'a> = (String, Vec<f64>, Option<f64>, bool);

/// Indices to draw: at most ~4000 points.
fn every(n: usize) -> usize {
    (n / 4000).max(1)
}

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// Stacked panels of time series: `(panel title, y label, series)`; a series may carry a
/// constant to draw dashed (e.g. a mean).
fn time_panels(
    path: &Path,
    title: &str,
    t: &[f64],
    panels: &[(&str, &str, Vec<Series>)],
) -> Result<(), String> {
    let root = BitMapBackend::new(path, (1100, 330 * panels.len() as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 24)).map_err(err)?;
    let areas = root.split_evenly((panels.len(), 1));
    let (t0, t1) = (t[0], *t.last().unwrap());
    let step = every(t.len());
    for (area, (name, ylabel, series)) in areas.iter().zip(panels) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for (_, ys, c, _) in series.iter().filter(|s| s.3) {
            for y in ys.iter().chain(c.iter()).filter(|y| y.is_finite()) {
                lo = lo.min(*y);
                hi = hi.max(*y);
            }
        }
        if !(lo < hi) {
            (lo, hi) = (lo - 1.0, hi + 1.0);
        }
        let pad = 0.05 * (hi - lo);
        let mut chart = ChartBuilder::on(area)
            .caption(*name, ("sans-serif", 18))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("time [s]")
            .y_desc(*ylabel)
            .draw()
            .map_err(err)?;
        for (i, (label, ys, constant, _)) in series.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            let pts: Vec<(f64, f64)> = t
                .iter()
                .zip(ys)
                .step_by(step)
                .map(|(a, b)| (*a, *b))
                .filter(|p| p.1.is_finite())
                .collect();
            chart
                .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                .map_err(err)?
                .label(label.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            if let Some(c) = constant {
                chart
                    .draw_series(DashedLineSeries::new(
                        vec![(t0, *c), (t1, *c)],
                        8,
                        5,
                        color.stroke_width(1),
                    ))
                    .map_err(err)?;
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(err)?;
    }
    root.present().map_err(err)
}

/// Reference against actual load path: a top view (x, y) and a side view (x, height = -z).
fn path_plot(path: &Path, title: &str, t: &Table) -> Result<(), String> {
    let root = BitMapBackend::new(path, (1100, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 24)).map_err(err)?;
    let (left, right) = root.split_horizontally(550);
    let views = [
        (&left, "top view", "y", false),
        (&right, "side view", "height -z", true),
    ];
    for (area, name, ylabel, side) in views {
        let get = |c: col::Vec3| -> Result<Vec<(f64, f64)>, String> {
            let x = t.col(&c.name('x'))?;
            let y = if side {
                t.col(&c.name('z'))?.iter().map(|z| -z).collect::<Vec<_>>()
            } else {
                t.col(&c.name('y'))?.to_vec()
            };
            Ok(x.iter()
                .zip(y)
                .step_by(every(x.len()))
                .map(|(a, b)| (*a, b))
                .collect())
        };
        let (reference, actual) = (get(col::P_D)?, get(col::P_LOAD)?);
        let all = reference.iter().chain(&actual);
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for p in all {
            x0 = x0.min(p.0);
            x1 = x1.max(p.0);
            y0 = y0.min(p.1);
            y1 = y1.max(p.1);
        }
        let span = (x1 - x0).max(y1 - y0).max(0.1) * 0.55;
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let mut chart = ChartBuilder::on(area)
            .caption(name, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d((cx - span)..(cx + span), (cy - span)..(cy + span))
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("x [m]")
            .y_desc(format!("{ylabel} [m]"))
            .draw()
            .map_err(err)?;
        for (i, (label, pts)) in [("reference p_d", reference), ("load p_L", actual)]
            .into_iter()
            .enumerate()
        {
            let color = Palette99::pick(i).to_rgba();
            chart
                .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                .map_err(err)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
    }
    root.present().map_err(err)
}

/// A line that sets the panel's range.
fn line(label: &str, values: &[f64]) -> Series<'static> {
    (label.to_string(), values.to_vec(), None, true)
}

fn xyz(t: &Table, c: col::Vec3, label: &str) -> Result<Vec<Series<'static>>, String> {
    ['x', 'y', 'z']
        .iter()
        .map(|&axis| Ok(line(&format!("{label} {axis}"), t.col(&c.name(axis))?)))
        .collect()
}

/// The same, drawn clipped to the other lines' range (a reference that may spike).
fn xyz_reference(t: &Table, c: col::Vec3, label: &str) -> Result<Vec<Series<'static>>, String> {
    Ok(xyz(t, c, label)?
        .into_iter()
        .map(|(l, v, c, _)| (l, v, c, false))
        .collect())
}

/// All plots of a run into `dir`; returns the files written. With `disturbance_free`, the same
/// scenario flown with the disturbance-free derivative model, its estimates are drawn beside the
/// run's own (`qsls validate --compare`).
pub fn plot_run(
    t: &Table,
    window: [f64; 2],
    title: &str,
    dir: &Path,
    disturbance_free: Option<&Table>,
) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(err)?;
    let time = t.col(col::TIME)?;
    let err_load = t.col(col::LOAD_ERROR)?;
    let in_window: Vec<f64> = time
        .iter()
        .zip(err_load)
        .filter(|(s, _)| **s >= window[0] && **s <= window[1])
        .map(|(_, e)| *e)
        .collect();
    let mean = in_window.iter().sum::<f64>() / in_window.len().max(1) as f64;
    let mut files = Vec::new();
    let f = dir.join("error.png");
    let mean_label = format!(
        "|e_p|, mean over [{}, {}] s = {:.4} m",
        window[0], window[1], mean
    );
    time_panels(
        &f,
        &format!("{title}: tracking error"),
        time,
        &[
            (
                "load position error",
                "|p_L - p_d| [m]",
                vec![(mean_label, err_load.to_vec(), Some(mean), true)],
            ),
            (
                "quadrotor position error",
                "|p_Q - p_Qd| [m]",
                vec![line("|p_Q - (p_d + l n_d)|", t.col(col::QUAD_ERROR)?)],
            ),
        ],
    )?;
    files.push(f);
    let f = dir.join("cable.png");
    time_panels(
        &f,
        &format!("{title}: cable"),
        time,
        &[
            (
                "cable angle from vertical",
                "theta [deg]",
                vec![line("theta = arccos(-n'e3)", t.col(col::CABLE_ANGLE)?)],
            ),
            (
                "cable angular velocity (as the controller measured it)",
                "|omega| [deg/s]",
                vec![line("|omega|", t.col(col::CABLE_RATE)?)],
            ),
            (
                "cable tension",
                "T_L [N]",
                vec![line("tension", t.col(col::TENSION)?)],
            ),
        ],
    )?;
    files.push(f);
    if t.has(&col::DELTA_L_HAT.name('x')) {
        files.push(estimates_plot(t, title, dir, disturbance_free)?);
    }
    if t.has(col::M_L) && t.has(col::M_L_TRUE) {
        let f = dir.join("load-estimates.png");
        time_panels(
            &f,
            &format!("{title}: the law's load mass and cable length against the truth"),
            time,
            &[
                (
                    "load mass (docs/control-law.md section 10)",
                    "m_L [kg]",
                    vec![
                        line("m_L the law used", t.col(col::M_L)?),
                        line("true m_L", t.col(col::M_L_TRUE)?),
                    ],
                ),
                (
                    "cable length (docs/control-law.md section 9)",
                    "l [m]",
                    vec![
                        line("l the law used", t.col(col::ELL)?),
                        line("true l", t.col(col::ELL_TRUE)?),
                    ],
                ),
            ],
        )?;
        files.push(f);
    }
    let f = dir.join("commands.png");
    time_panels(
        &f,
        &format!("{title}: commands"),
        time,
        &[
            (
                "collective thrust",
                "T [N]",
                vec![line("T", t.col(col::THRUST)?)],
            ),
            (
                "body-rate command",
                "omega_Q [rad/s]",
                xyz(t, col::BODY_RATE, "omega_Q")?,
            ),
        ],
    )?;
    files.push(f);
    let f = dir.join("path.png");
    path_plot(&f, &format!("{title}: load path"), t)?;
    files.push(f);
    Ok(files)
}

/// The UDE estimates against the external-force parts of the lumped disturbances (laws that
/// estimate them only).
fn estimates_plot(
    t: &Table,
    title: &str,
    dir: &Path,
    disturbance_free: Option<&Table>,
) -> Result<PathBuf, String> {
    let time = t.col(col::TIME)?;
    let f = dir.join("estimates.png");
    let mut load = xyz(t, col::DELTA_L_HAT, "Delta_L-hat")?;
    load.extend(xyz_reference(
        t,
        col::DELTA_L_EXTERNAL,
        "external-force part of Delta_L",
    )?);
    let mut cable = xyz(t, col::DELTA_C_HAT, "Delta_C-hat")?;
    if let Some(free) = disturbance_free {
        let label = "(disturbance-free model)";
        load.extend(xyz(
            free,
            col::DELTA_L_HAT,
            &format!("Delta_L-hat {label}"),
        )?);
        cable.extend(xyz(
            free,
            col::DELTA_C_HAT,
            &format!("Delta_C-hat {label}"),
        )?);
    }
    cable.extend(xyz_reference(
        t,
        col::DELTA_C_EXTERNAL,
        "external-force part of Delta_C",
    )?);
    time_panels(
        &f,
        &format!("{title}: UDE estimates"),
        time,
        &[
            (
                "load UDE estimate and the lumped disturbance the external forces make (below (8))",
                "Delta_L [m/s2]",
                load,
            ),
            (
                "cable UDE estimate and the lumped disturbance the external forces make",
                "Delta_C [rad/s2]",
                cable,
            ),
        ],
    )?;
    Ok(f)
}

/// A progress bar of `len` runs drawn with the indicatif `template`, or a hidden one when not
/// `shown` (sweeps and `qsls validate`).
pub fn progress_bar(len: usize, shown: bool, template: &str) -> Result<ProgressBar, String> {
    let bar = if shown {
        ProgressBar::new(len as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(ProgressStyle::with_template(template).map_err(|e| e.to_string())?);
    Ok(bar)
}

/// `dir/histogram.png`: the sweep's mean load errors of the runs that did not fail (nothing
/// when every run failed).
pub fn sweep_histogram(dir: &Path, s: &crate::sweep::Sweep) -> Result<(), String> {
    let errs: Vec<f64> = s
        .runs
        .iter()
        .filter(|r| !r.failed)
        .map(|r| r.mean_load_error_m * 100.0)
        .collect();
    if errs.is_empty() {
        return Ok(());
    }
    let (lo, hi) = errs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let bins = 30usize;
    let width = ((hi - lo) / bins as f64).max(1e-9);
    let mut counts = vec![0u32; bins];
    for e in &errs {
        counts[(((e - lo) / width) as usize).min(bins - 1)] += 1;
    }
    let path = dir.join("histogram.png");
    let root = BitMapBackend::new(&path, (900, 500)).into_drawing_area();
    let e = |x: DrawingAreaErrorKind<_>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "{}: mean load error over {} runs ({} failed)",
                s.identity.scenario, s.stats.runs, s.stats.failures
            ),
            ("sans-serif", 20),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(
            lo..(lo + width * bins as f64),
            0u32..(counts.iter().copied().max().unwrap_or(1) + 1),
        )
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("steady-state mean load error [cm]")
        .y_desc("runs")
        .draw()
        .map_err(e)?;
    chart
        .draw_series(counts.iter().enumerate().map(|(i, &c)| {
            let x0 = lo + i as f64 * width;
            Rectangle::new([(x0, 0), (x0 + width, c)], RGBColor(70, 110, 200).filled())
        }))
        .map_err(e)?;
    root.present().map_err(e)
}

/// `path`: one bar per case of the realism study (its mean load error [mm]), the ideal case's
/// level as a line.
pub fn realism_bars(
    path: &Path,
    title: &str,
    labels: &[String],
    values_mm: &[f64],
) -> Result<(), String> {
    let n = labels.len();
    let top = values_mm
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max)
        * 1.15
        + 1e-3;
    let root = BitMapBackend::new(path, (1000, 520)).into_drawing_area();
    let e = |x: DrawingAreaErrorKind<_>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(70)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..n as f64, 0f64..top)
        .map_err(e)?;
    let name = |x: &f64| {
        let i = x.floor() as usize;
        if (x - i as f64 - 0.5).abs() < 1e-6 && i < n {
            labels[i].clone()
        } else {
            String::new()
        }
    };
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(2 * n + 1)
        .x_label_formatter(&name)
        .y_desc("mean load error [mm]")
        .draw()
        .map_err(e)?;
    chart
        .draw_series(values_mm.iter().enumerate().map(|(i, &v)| {
            let colour = if i == 0 {
                RGBColor(120, 120, 120)
            } else if i + 1 == n {
                RGBColor(200, 70, 60)
            } else {
                RGBColor(70, 110, 200)
            };
            let v = if v.is_finite() { v } else { top };
            Rectangle::new(
                [(i as f64 + 0.15, 0.0), (i as f64 + 0.85, v)],
                colour.filled(),
            )
        }))
        .map_err(e)?;
    if let Some(&ideal) = values_mm.first() {
        chart
            .draw_series(LineSeries::new(
                [(0.0, ideal), (n as f64, ideal)],
                BLACK.stroke_width(1),
            ))
            .map_err(e)?;
    }
    root.present().map_err(e)
}
