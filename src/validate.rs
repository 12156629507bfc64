//! `qsls validate`: run the paper's simulation (`sim-*`) and experiment (`exp-*`) scenarios,
//! check each against the paper's number and its own criteria, cross-check the MuJoCo runs on
//! the rigid plant, plot every run (and with `--videos` render a clip of each), and write
//! `report.md` and `report.html` ([`crate::report`]).

use crate::output::write_run;
use crate::plot::{Table, plot_run};
use crate::runner::{RunOutput, Summary};
use crate::scenario::{self, Criteria, Overrides, PlantKind, Scenario};
use controller::{Choice, LawKind};
use nalgebra::Vector3;
use rayon::prelude::*;
use std::path::Path;

pub use crate::report::table;

/// What a [`Check`] checks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CheckKind {
    /// The scenario's metric at or under the paper's figure.
    Paper,
    /// A strike on the load damped ([`Criteria::strike_settle_s`], `strike_angle_deg`).
    StrikeDamped,
    /// `Δ̂_L` settles with the wind's sign.
    WindSign,
    /// The mean `Δ̂_L` is within [`Criteria::estimate_tolerance`] of the external-force part.
    Estimate,
    /// The load error back under [`Criteria::wind_error_m`] after a wind change.
    WindSettles,
}

/// One criterion and how the run did.
#[derive(Clone, Debug)]
pub struct Check {
    pub kind: CheckKind,
    pub name: String,
    pub passed: bool,
    pub detail: String,
}

/// One scenario's outcome.
#[derive(Clone, Debug)]
pub struct Row {
    pub scenario: Scenario,
    pub summary: Summary,
    pub checks: Vec<Check>,
    /// The same scenario on the rigid plant (for MuJoCo runs).
    pub cross: Option<Summary>,
    /// The same scenario with each baseline controller (`--compare`).
    pub compare: Vec<(LawKind, Summary)>,
    /// The same scenario with each of the default law's own options turned back
    /// ([`VARIANTS`], by index; `--compare`, where the row flies the default `ude`).
    pub variants: Vec<(usize, Summary)>,
    /// The plots written into the run's folder (file names).
    pub plots: Vec<String>,
    /// The run's video, where one was asked for (`--videos`).
    pub video: Video,
}

/// A run's video in the report.
#[derive(Clone, Debug, PartialEq)]
pub enum Video {
    /// Not asked for.
    NotAsked,
    /// Written into the run's folder (the file name).
    Written(String),
    /// Asked for and not made: why (no GL context, no renderer, ...).
    Failed(String),
}

/// The clip `--videos` renders of each run: its last [`VIDEO_SPAN_S`] simulated seconds at
/// twice the speed, 640x360 at 20 frames a second (160 frames), following the load.
pub const VIDEO_SPAN_S: f64 = 16.0;
const VIDEO_FILE: &str = "flight.mp4";

/// What `qsls validate` does beside flying the paper's scenarios.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Also fly each baseline law and each of the default's variants (`--compare`).
    pub compare: bool,
    /// Show a progress bar.
    pub progress: bool,
    /// Render a clip of each run into its folder for the report (`--videos`).
    pub videos: bool,
    /// Only these scenarios (of [`scenario_names`]); all when empty (`--only`).
    pub only: Vec<String>,
    /// Also fly the realism study with this many Monte-Carlo runs per experiment
    /// (`--realism-study`, `--realism-runs`; [`crate::realism_study`]).
    pub realism_runs: Option<usize>,
    /// The Monte-Carlo's seed (`--realism-seed`).
    pub realism_seed: u64,
    /// `--set`s applied to every scenario flown.
    pub sets: Vec<String>,
    /// Go on with the realism study's draws an interrupted run left in `out/realism-draws.jsonl`
    /// (`--resume`; the rest is flown again).
    pub resume: bool,
}

/// Why `qsls validate` did not write its report.
#[derive(Debug, thiserror::Error)]
pub enum ValidateError {
    #[error("{0}")]
    Failed(String),
    /// A stop was asked for (SIGINT, SIGTERM): `kept` says what reached the disk.
    #[error("interrupted {during}: {kept}")]
    Interrupted { during: String, kept: String },
}

impl From<String> for ValidateError {
    fn from(e: String) -> Self {
        ValidateError::Failed(e)
    }
}

/// The default law's options that `--compare` turns back one at a time: the column's name and
/// its `--set` (docs/control-law.md §11).
pub const VARIANTS: [(&str, &str); 6] = [
    (
        "ude, attitude measured",
        "controller.options.attitude_prediction=\"off\"",
    ),
    (
        "ude, velocities measured",
        "controller.options.velocity_estimate=\"measured\"",
    ),
    (
        "ude, jumps into the UDEs",
        "controller.options.velocity_estimate=\"observer-jumps-in-udes\"",
    ),
    ("ude, mass told", "controller.options.load_mass=\"told\""),
    (
        "ude, mass without handover",
        "controller.options.load_mass=\"estimated-no-handover\"",
    ),
    ("ude, l told", "controller.options.cable_length=\"told\""),
];

/// Why a run is in the batch.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Role {
    Main,
    Cross,
    Compare(LawKind),
    Variant(usize),
}

/// The whole validation.
#[derive(Clone, Debug)]
pub struct Report {
    pub rows: Vec<Row>,
    /// The realism study, where asked for (`--realism-study`).
    pub realism: Vec<crate::realism_study::StudyRow>,
}

impl Report {
    pub fn all_ran(&self) -> bool {
        self.rows
            .iter()
            .all(|r| !r.summary.diverged && r.cross.as_ref().is_none_or(|c| !c.diverged))
    }
}

/// Value of a summary field by its `summary.json` name.
pub(crate) fn metric(s: &Summary, name: &str) -> Option<f64> {
    serde_json::to_value(s).ok()?.get(name)?.as_f64()
}

/// Scenario-specific criteria: strikes damped, wind estimated with its sign.
pub(crate) fn checks(s: &Scenario, out: &RunOutput) -> Vec<Check> {
    let mut c = Vec::new();
    let k = &s.criteria;
    if let Some(p) = &s.paper {
        let ours = metric(&out.summary, &p.metric).unwrap_or(f64::NAN);
        c.push(Check {
            kind: CheckKind::Paper,
            name: format!("{} at or under the paper's", p.metric),
            passed: ours <= p.value,
            detail: format!("{ours:.4} vs {:.4}", p.value),
        });
    }
    let samples = &out.samples;
    let impulses = &s.disturbance.impulses;
    for (i, imp) in impulses.iter().enumerate() {
        let end = impulses.get(i + 1).map_or(s.duration_s, |n| n.t_s);
        let after: Vec<_> = samples
            .iter()
            .filter(|x| x.t >= imp.t_s + k.strike_settle_s && x.t < end)
            .collect();
        let worst = after.iter().map(|x| x.cable_angle_deg).fold(0.0, f64::max);
        let peak = samples
            .iter()
            .filter(|x| x.t >= imp.t_s && x.t < imp.t_s + k.strike_settle_s)
            .map(|x| x.cable_rate_deg_s)
            .fold(0.0, f64::max);
        c.push(Check {
            kind: CheckKind::StrikeDamped,
            name: format!(
                "strike {} at {} s damped: angle < {} deg after {} s",
                i + 1,
                imp.t_s,
                k.strike_angle_deg,
                k.strike_settle_s
            ),
            passed: !after.is_empty() && worst < k.strike_angle_deg,
            detail: format!("peak cable rate {peak:.0} deg/s, then angle <= {worst:.2} deg"),
        });
    }
    let wind = &s.disturbance.wind;
    let mut changes: Vec<f64> = wind.iter().flat_map(|w| [w.from_s, w.to_s]).collect();
    changes.sort_by(f64::total_cmp);
    for w in wind {
        let dir = nalgebra::Vector3::from(w.velocity_m_s).normalize();
        let late: Vec<_> = samples
            .iter()
            .filter(|x| x.t >= w.to_s - k.estimate_window_s && x.t < w.to_s)
            .collect();
        let along =
            late.iter().map(|x| delta_l_hat(x).dot(&dir)).sum::<f64>() / late.len().max(1) as f64;
        c.push(Check {
            kind: CheckKind::WindSign,
            name: format!(
                "wind {:?} m/s from {} s: Delta_L-hat settles with its sign",
                w.velocity_m_s, w.from_s
            ),
            passed: along > 0.0,
            detail: format!(
                "mean Delta_L-hat along the wind over the last {} s: {along:+.3} m/s2",
                k.estimate_window_s
            ),
        });
    }
    c.extend(estimate_checks(s, out));
    for (i, &t0) in changes.iter().enumerate() {
        let end = changes.get(i + 1).copied().unwrap_or(s.duration_s);
        let worst = samples
            .iter()
            .filter(|x| x.t >= t0 + k.wind_settle_s && x.t < end)
            .map(|x| x.load_error)
            .fold(0.0, f64::max);
        c.push(Check {
            kind: CheckKind::WindSettles,
            name: format!(
                "wind change at {t0} s: load error < {} cm after {} s",
                k.wind_error_m * 100.0,
                k.wind_settle_s
            ),
            passed: worst < k.wind_error_m,
            detail: format!("max {:.2} cm", worst * 100.0),
        });
    }
    c
}

/// A sample's `Δ̂_L` [m/s²]; NaN for a law without the load UDE (its estimate checks fail).
fn delta_l_hat(x: &crate::runner::Sample) -> Vector3<f64> {
    x.diagnostics
        .law
        .delta_l_hat()
        .unwrap_or_else(|| Vector3::repeat(f64::NAN))
}

/// The estimates are truthful: over the last [`Criteria::estimate_window_s`] (10 s) of each phase
/// of a steady external force (a wind phase, or the whole run under a constant force), the mean
/// `Δ̂_L` is within [`Criteria::estimate_tolerance`] (10 %) of the
/// mean external-force part of the lumped `Δ_L` (the formulas below (8), `Sample::delta_l_external`).
///
/// `Δ_L` also holds what the plant does that the controller's model does not (on MuJoCo: rotor
/// lag, the rate loop, a tether offset), which the UDE estimates as well. Where the phase has 5 s
/// of calm before it, the estimate is taken relative to its mean over that calm, so that only
/// what the force adds is compared with what the force makes.
fn estimate_checks(s: &Scenario, out: &RunOutput) -> Vec<Check> {
    let d = &s.disturbance;
    let Criteria {
        estimate_window_s: window,
        estimate_tolerance: tolerance,
        calm_s: calm_for,
        ..
    } = s.criteria;
    // (what, start, end) of each phase
    let mut phases: Vec<(String, f64, f64)> = d
        .wind
        .iter()
        .map(|w| (format!("wind {:?} m/s", w.velocity_m_s), w.from_s, w.to_s))
        .collect();
    let constant_force = d.constant_load_n != [0.0; 3] || d.constant_quad_n != [0.0; 3];
    if constant_force {
        let what = format!(
            "constant force {:?} N on the load, {:?} N on the quadrotor",
            d.constant_load_n, d.constant_quad_n
        );
        phases.push((what, 0.0, s.duration_s));
    }
    let calm = |from: f64, to: f64| {
        from >= 0.0 && !constant_force && d.wind.iter().all(|w| w.to_s <= from || w.from_s >= to)
    };
    // the mean of a signal over the samples that stepped the plant in [from, to)
    let mean = |from: f64, to: f64, f: &dyn Fn(&crate::runner::Sample) -> Vector3<f64>| {
        let v: Vec<Vector3<f64>> = out
            .samples
            .iter()
            .filter(|x| x.t >= from && x.t < to)
            .map(f)
            .collect();
        (!v.is_empty()).then(|| v.iter().sum::<Vector3<f64>>() / v.len() as f64)
    };
    phases
        .into_iter()
        .map(|(what, start, end)| {
            let estimate = mean(end - window, end, &delta_l_hat);
            let truth = mean(end - window, end, &|x| x.delta_l_external);
            let (baseline, relative_to) = if calm(start - calm_for, start) {
                let b = mean(start - calm_for, start, &delta_l_hat);
                (
                    b,
                    format!(", relative to the calm {}-{start} s", start - calm_for),
                )
            } else {
                (Some(Vector3::zeros()), String::new())
            };
            let (Some(estimate), Some(truth), Some(baseline)) = (estimate, truth, baseline) else {
                return Check {
                    kind: CheckKind::Estimate,
                    name: format!(
                        "{what}: mean Delta_L-hat within {} % of the external-force part",
                        tolerance * 100.0
                    ),
                    passed: false,
                    detail: "the run ended before the phase".into(),
                };
            };
            let added = estimate - baseline;
            let rel = (added - truth).norm() / truth.norm();
            let v = |x: &Vector3<f64>| format!("[{:.4}, {:.4}, {:.4}]", x.x, x.y, x.z);
            Check {
                kind: CheckKind::Estimate,
                name: format!(
                    "{what}: mean Delta_L-hat within {} % of the external-force part",
                    tolerance * 100.0
                ),
                passed: rel <= tolerance,
                detail: format!(
                    "last {window} s before {end} s{relative_to}: Delta_L-hat {} vs {} m/s2 ({:.1} %)",
                    v(&added),
                    v(&truth),
                    rel * 100.0
                ),
            }
        })
        .collect()
}

/// The scenarios `qsls validate` runs: the paper's simulations and experiments, and the
/// constant-force hover that checks the estimates.
/// The scenarios `qsls validate` flies: every `sim-*`, every `exp-*` and `hover-force`.
pub fn scenario_names() -> Vec<&'static str> {
    scenario::builtin_names()
        .into_iter()
        .filter(|n| n.starts_with("sim-") || n.starts_with("exp-") || *n == "hover-force")
        .collect()
}

/// Run everything, write `out/<scenario>/…`, `out/report.md` and `out/report.html`.
/// `overrides` (`--plant`, `--controller`) apply to every scenario; `options.compare` adds a
/// run per baseline ([`LawKind::baselines`]) and per variant ([`VARIANTS`]).
pub fn validate(
    out: &Path,
    overrides: &Overrides,
    options: &Options,
) -> Result<Report, ValidateError> {
    let all = scenario_names();
    if let Some(bad) = options.only.iter().find(|n| !all.contains(&n.as_str())) {
        return Err(ValidateError::Failed(format!(
            "--only: `{bad}` is not one of the validated scenarios ({})",
            all.join(", ")
        )));
    }
    let compare = options.compare;
    let progress = options.progress;
    let mut jobs: Vec<(Scenario, Role)> = Vec::new();
    for name in all
        .into_iter()
        .filter(|n| options.only.is_empty() || options.only.iter().any(|o| o == n))
    {
        let s = scenario::load_with(name, &options.sets, overrides).map_err(|e| e.to_string())?;
        jobs.push((s.clone(), Role::Main));
        if s.plant.kind == PlantKind::Mujoco {
            let mut r = s.clone();
            r.plant.kind = PlantKind::Rigid;
            jobs.push((r, Role::Cross));
        }
        if compare {
            for kind in LawKind::baselines() {
                let mut r = s.clone();
                r.controller.kind = kind;
                jobs.push((r, Role::Compare(kind)));
            }
            if s.controller.kind == LawKind::Ude {
                for (i, (_, set)) in VARIANTS.iter().enumerate() {
                    let mut sets = options.sets.clone();
                    sets.push(set.to_string());
                    let r =
                        scenario::load_with(name, &sets, overrides).map_err(|e| e.to_string())?;
                    jobs.push((r, Role::Variant(i)));
                }
            }
        }
    }
    let bar = crate::plot::progress_bar(
        jobs.len(),
        progress,
        "{bar:40} {pos}/{len} runs {msg} [{elapsed}]",
    )?;
    let flown = crate::batch::run_plain(
        &jobs,
        |(s, _)| {
            let run = s.run().map_err(|e| e.to_string());
            bar.set_message(s.name.clone());
            run
        },
        &|| bar.inc(1),
    );
    bar.finish_and_clear();
    let runs = match flown? {
        crate::batch::Outcome::Complete(runs) => runs,
        crate::batch::Outcome::Interrupted { done, total } => {
            return Err(ValidateError::Interrupted {
                during: format!("flying the scenarios ({} of {total} runs done)", done.len()),
                kept: "nothing yet (the realism study's draws are kept as they end)".into(),
            });
        }
    };
    let results: Vec<(Scenario, Role, RunOutput)> = jobs
        .into_iter()
        .zip(runs)
        .map(|((s, role), run)| (s, role, run))
        .collect();
    // the disturbance-free runs' estimates go into the main runs' estimates plots
    let free_runs: std::collections::HashMap<String, Table> = results
        .iter()
        .filter(|(_, role, _)| *role == Role::Compare(LawKind::UdeDisturbanceFree))
        .map(|(s, _, run)| (s.name.clone(), Table::from_samples(&run.samples)))
        .collect();
    let mut rows: Vec<Row> = Vec::new();
    let mut extra = Vec::new();
    for (s, role, run) in results {
        if role != Role::Main {
            extra.push((s.name.clone(), role, run.summary));
            continue;
        }
        let dir = out.join(&s.name);
        write_run(&dir, &run, 1)
            .and_then(|()| crate::output::write_scenario(&dir, &s))
            .map_err(|e| format!("cannot write {}: {e}", dir.display()))?;
        let free = (run.summary.controller == LawKind::Ude.name())
            .then(|| free_runs.get(&s.name))
            .flatten();
        let plots = plot_run(
            &Table::from_samples(&run.samples),
            s.window_s,
            &s.name,
            &dir,
            free,
        )?
        .iter()
        .filter_map(|p| Some(p.file_name()?.to_string_lossy().into_owned()))
        .collect();
        rows.push(Row {
            plots,
            video: Video::NotAsked,
            checks: checks(&s, &run),
            summary: run.summary,
            cross: None,
            compare: Vec::new(),
            variants: Vec::new(),
            scenario: s,
        });
    }
    for (name, role, summary) in extra {
        if let Some(row) = rows.iter_mut().find(|r| r.scenario.name == name) {
            match role {
                Role::Cross => row.cross = Some(summary),
                Role::Compare(kind) => row.compare.push((kind, summary)),
                Role::Variant(i) => row.variants.push((i, summary)),
                Role::Main => {}
            }
        }
    }
    rows.sort_by(|a, b| a.scenario.name.cmp(&b.scenario.name));
    for row in &mut rows {
        row.variants.sort_by_key(|v| v.0);
    }
    if options.videos {
        render_videos(out, &mut rows, progress)?;
    }
    let realism = match options.realism_runs {
        Some(runs) => match crate::realism_study::study(
            out,
            overrides,
            &options.sets,
            &options.only,
            runs,
            options.realism_seed,
            progress,
            options.resume,
        )? {
            crate::realism_study::Studied::Complete(rows) => rows,
            crate::realism_study::Studied::Interrupted {
                done,
                total,
                journal,
            } => {
                return Err(ValidateError::Interrupted {
                    during: "flying the realism study".into(),
                    kept: format!("{done} of {total} draws, in {}", journal.display()),
                });
            }
        },
        None => Vec::new(),
    };
    let report = Report { rows, realism };
    for (file, text) in [
        ("report.md", crate::report::markdown(&report)),
        ("report.html", crate::report::html(&report)),
    ] {
        std::fs::write(out.join(file), text)
            .map_err(|e| ValidateError::Failed(format!("cannot write {file}: {e}")))?;
    }
    Ok(report)
}

/// Render each row's clip ([`VIDEO_SPAN_S`]) into its folder, two at a time. A clip that cannot
/// be made (no GL context, no renderer) is reported in its row, once on stderr, and stops
/// nothing else.
fn render_videos(out: &Path, rows: &mut [Row], progress: bool) -> Result<(), String> {
    let bar = crate::plot::progress_bar(
        rows.len(),
        progress,
        "{bar:40} {pos}/{len} videos {msg} [{elapsed}]",
    )?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .map_err(|e| format!("cannot start the renderers' threads: {e}"))?;
    let videos: Vec<Video> = pool.install(|| {
        rows.par_iter()
            .map(|row| {
                let dir = out.join(&row.scenario.name);
                let start = (row.scenario.duration_s - VIDEO_SPAN_S).max(0.0);
                let args: Vec<String> = [
                    "--size", "640x360", "--fps", "20", "--speed", "2", "--start",
                ]
                .iter()
                .map(|a| a.to_string())
                .chain([start.to_string()])
                .collect();
                let v = match crate::animate::render(&dir, &dir.join(VIDEO_FILE), &args) {
                    Ok(()) => Video::Written(VIDEO_FILE.into()),
                    Err(e) => Video::Failed(e),
                };
                bar.inc(1);
                bar.set_message(row.scenario.name.clone());
                v
            })
            .collect()
    });
    bar.finish_and_clear();
    if let Some(Video::Failed(why)) = videos.iter().find(|v| matches!(v, Video::Failed(_))) {
        eprintln!("warning: not every video was made (the report says which): {why}");
    }
    for (row, v) in rows.iter_mut().zip(videos) {
        row.video = v;
    }
    Ok(())
}
