//! `qsls sweep`: one scenario, many runs with random disturbance seeds and parameters drawn
//! uniformly in given ranges, in parallel; statistics, failures with their seeds, a histogram.

use crate::scenario::{self, Overrides};
use controller::Choice;
use indicatif::{ProgressBar, ProgressStyle};
use plotters::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;
use std::path::Path;

/// `key=lo..hi`: draw `key` uniformly in `[lo, hi]`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Vary {
    pub key: String,
    pub lo: f64,
    pub hi: f64,
}

impl std::str::FromStr for Vary {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let (key, range) = s
            .split_once('=')
            .ok_or(format!("--vary '{s}': expected key=lo..hi"))?;
        let (lo, hi) = range
            .split_once("..")
            .ok_or(format!("--vary '{s}': expected a range lo..hi"))?;
        let num = |x: &str| {
            x.trim()
                .parse::<f64>()
                .map_err(|_| format!("--vary '{s}': '{x}' is not a number"))
        };
        let (lo, hi) = (num(lo)?, num(hi)?);
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(format!("--vary '{s}': need finite lo <= hi"));
        }
        Ok(Vary {
            key: key.trim().to_string(),
            lo,
            hi,
        })
    }
}

/// One run of a sweep.
#[derive(Clone, Debug, Serialize)]
pub struct SweepRun {
    pub index: usize,
    /// The disturbance (and sensing) seed.
    pub seed: u64,
    /// The drawn values, in the order of the `--vary` keys.
    pub values: Vec<f64>,
    pub mean_load_error_m: f64,
    pub min_tension_n: f64,
    pub diverged: bool,
    /// Diverged; or, on the analytic (always taut) plant, the cable would have had to push
    /// (tension ≤ 0). The rigid plants model a slack cable, so slack alone is no failure there.
    pub failed: bool,
}

/// Statistics over the runs that did not fail.
#[derive(Clone, Debug, Serialize)]
pub struct SweepStats {
    pub runs: usize,
    pub failures: usize,
    pub failed_seeds: Vec<u64>,
    pub median_mean_load_error_m: f64,
    pub p95_mean_load_error_m: f64,
    pub max_mean_load_error_m: f64,
    pub min_tension_n: f64,
    pub wall_time_s: f64,
    pub runs_per_second: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct Sweep {
    pub scenario: String,
    pub controller: String,
    pub plant: String,
    pub varies: Vec<Vary>,
    pub stats: SweepStats,
    pub runs: Vec<SweepRun>,
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// Run the sweep (`sets` apply to every run before the drawn values).
pub fn sweep(
    name: &str,
    runs: usize,
    varies: &[Vary],
    sets: &[String],
    overrides: &Overrides,
    base_seed: u64,
    progress: bool,
) -> Result<Sweep, String> {
    let base = scenario::load_with(name, sets, overrides)?;
    let start = std::time::Instant::now();
    let bar = if progress {
        ProgressBar::new(runs as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs [{elapsed} < {eta}]")
            .map_err(|e| e.to_string())?,
    );
    let results: Vec<Result<SweepRun, String>> = (0..runs)
        .into_par_iter()
        .map(|i| {
            let seed = base_seed.wrapping_mul(1_000_003).wrapping_add(i as u64);
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let values: Vec<f64> = varies
                .iter()
                .map(|v| v.lo + (v.hi - v.lo) * rng.random::<f64>())
                .collect();
            let mut run_sets = sets.to_vec();
            run_sets.push(format!("disturbance.seed={seed}"));
            run_sets.push(format!("sensing.seed={}", seed ^ 0x5eed));
            for (v, x) in varies.iter().zip(&values) {
                run_sets.push(format!("{}={x}", v.key));
            }
            let s = scenario::load_with(name, &run_sets, overrides)?;
            let out = s.run()?;
            bar.inc(1);
            let m = &out.summary;
            let taut_model = s.plant.kind == scenario::PlantKind::Analytic;
            let failed = m.diverged || (taut_model && !(m.min_tension_whole_run_n > 0.0));
            Ok(SweepRun {
                index: i,
                seed,
                values,
                mean_load_error_m: m.mean_load_error_m,
                min_tension_n: m.min_tension_whole_run_n,
                diverged: m.diverged,
                failed,
            })
        })
        .collect();
    bar.finish_and_clear();
    let runs_out: Vec<SweepRun> = results.into_iter().collect::<Result<_, _>>()?;
    let wall = start.elapsed().as_secs_f64();
    let mut ok: Vec<f64> = runs_out
        .iter()
        .filter(|r| !r.failed)
        .map(|r| r.mean_load_error_m)
        .collect();
    ok.sort_by(f64::total_cmp);
    let stats = SweepStats {
        runs,
        failures: runs_out.iter().filter(|r| r.failed).count(),
        failed_seeds: runs_out
            .iter()
            .filter(|r| r.failed)
            .map(|r| r.seed)
            .collect(),
        median_mean_load_error_m: quantile(&ok, 0.5),
        p95_mean_load_error_m: quantile(&ok, 0.95),
        max_mean_load_error_m: ok.last().copied().unwrap_or(f64::NAN),
        min_tension_n: runs_out
            .iter()
            .map(|r| r.min_tension_n)
            .fold(f64::INFINITY, f64::min),
        wall_time_s: wall,
        runs_per_second: runs as f64 / wall,
    };
    Ok(Sweep {
        scenario: name.to_string(),
        controller: base.controller.kind.name().to_string(),
        plant: base.plant.kind.name().to_string(),
        varies: varies.to_vec(),
        stats,
        runs: runs_out,
    })
}

/// The one-table summary.
pub fn summary_table(s: &Sweep) -> String {
    let st = &s.stats;
    format!(
        "| scenario | plant | controller | runs | failures | median | p95 | max | min tension | runs/s |\n|---|---|---|---|---|---|---|---|---|---|\n| {} | {} | {} | {} | {} | {:.2} cm | {:.2} cm | {:.2} cm | {:.3} N | {:.1} |\n{}",
        s.scenario,
        s.plant,
        s.controller,
        st.runs,
        st.failures,
        st.median_mean_load_error_m * 100.0,
        st.p95_mean_load_error_m * 100.0,
        st.max_mean_load_error_m * 100.0,
        st.min_tension_n,
        st.runs_per_second,
        if st.failed_seeds.is_empty() {
            String::new()
        } else {
            format!("failed seeds: {:?}\n", st.failed_seeds)
        }
    )
}

/// Write `sweep.json` and `histogram.png` into `dir`.
pub fn write(dir: &Path, s: &Sweep) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    std::fs::write(
        dir.join("sweep.json"),
        serde_json::to_string_pretty(s).map_err(|e| e.to_string())? + "\n",
    )
    .map_err(|e| e.to_string())?;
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
                s.scenario, s.stats.runs, s.stats.failures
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
