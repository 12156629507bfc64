//! `qsls validate`: run the paper's simulation (`sim-*`) and experiment (`exp-*`) scenarios,
//! check each against the paper's number and its own criteria, cross-check the MuJoCo runs on
//! the rigid plant, plot every run, and write `report.md`.

use crate::output::write_run;
use crate::plot::{Table, plot_run};
use crate::runner::{RunOutput, Summary};
use crate::scenario::{self, Criteria, Overrides, PlantKind, Scenario};
use controller::{Choice, LawKind};
use nalgebra::Vector3;
use rayon::prelude::*;
use std::fmt::Write;
use std::path::Path;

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
}

/// The default law's options that `--compare` turns back one at a time: the column's name and
/// its `--set` (docs/control-law.md §11).
pub const VARIANTS: [(&str, &str); 3] = [
    (
        "ude, fixed gains",
        "controller.options.gain_schedule=\"fixed\"",
    ),
    ("ude, mass told", "controller.options.load_mass=\"told\""),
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
}

impl Report {
    pub fn all_ran(&self) -> bool {
        self.rows
            .iter()
            .all(|r| !r.summary.diverged && r.cross.as_ref().is_none_or(|c| !c.diverged))
    }
}

/// Value of a summary field by its `summary.json` name.
fn metric(s: &Summary, name: &str) -> Option<f64> {
    serde_json::to_value(s).ok()?.get(name)?.as_f64()
}

/// Scenario-specific criteria: strikes damped, wind estimated with its sign.
fn checks(s: &Scenario, out: &RunOutput) -> Vec<Check> {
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
fn names() -> Vec<&'static str> {
    scenario::builtin_names()
        .into_iter()
        .filter(|n| n.starts_with("sim-") || n.starts_with("exp-") || *n == "hover-force")
        .collect()
}

/// Run everything, write `out/<scenario>/…` and `out/report.md`. `overrides` (`--plant`,
/// `--controller`) apply to every scenario; `compare` adds a run per baseline
/// ([`LawKind::baselines`]).
pub fn validate(
    out: &Path,
    overrides: &Overrides,
    compare: bool,
    progress: bool,
) -> Result<Report, String> {
    let mut jobs: Vec<(Scenario, Role)> = Vec::new();
    for name in names() {
        let s = scenario::load_with(name, &[], overrides).map_err(|e| e.to_string())?;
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
                    let r = scenario::load_with(name, &[set.to_string()], overrides)
                        .map_err(|e| e.to_string())?;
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
    let results: Vec<Result<(Scenario, Role, RunOutput), String>> = jobs
        .into_par_iter()
        .map(|(s, role)| {
            let run = s.run().map_err(|e| e.to_string())?;
            bar.inc(1);
            bar.set_message(s.name.clone());
            Ok((s, role, run))
        })
        .collect();
    bar.finish_and_clear();
    let results: Vec<(Scenario, Role, RunOutput)> =
        results.into_iter().collect::<Result<_, _>>()?;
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
        write_run(&dir, &run, 1).map_err(|e| format!("cannot write {}: {e}", dir.display()))?;
        let free = (run.summary.controller == LawKind::Ude.name())
            .then(|| free_runs.get(&s.name))
            .flatten();
        plot_run(
            &Table::from_samples(&run.samples),
            s.window_s,
            &s.name,
            &dir,
            free,
        )?;
        rows.push(Row {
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
    let report = Report { rows };
    std::fs::write(out.join("report.md"), markdown(&report))
        .map_err(|e| format!("cannot write report.md: {e}"))?;
    Ok(report)
}

/// A compared run's cell: its mean load error, or when it diverged.
fn cell(c: Option<&Summary>) -> String {
    match c {
        Some(c) if c.diverged => {
            format!("diverged at {:.1} s", c.diverged_at_s.unwrap_or(f64::NAN))
        }
        Some(c) => format!("{:.2} cm", c.mean_load_error_m * 100.0),
        None => "–".into(),
    }
}

/// The summary table printed by `qsls validate` and at the top of `report.md`: one row per
/// scenario, a column per baseline and per [`VARIANTS`] entry with `--compare`.
pub fn table(r: &Report) -> String {
    let kinds: Vec<LawKind> = r
        .rows
        .first()
        .map(|row| row.compare.iter().map(|c| c.0).collect())
        .unwrap_or_default();
    let variants = r.rows.iter().any(|row| !row.variants.is_empty());
    let n_variants = if variants { VARIANTS.len() } else { 0 };
    let mut t = String::from(
        "| scenario | plant | controller | paper | ours | at or under | other checks | diverged |",
    );
    for k in &kinds {
        let _ = write!(t, " {} |", k.name());
    }
    for (name, _) in VARIANTS.iter().take(n_variants) {
        let _ = write!(t, " {name} |");
    }
    t += "\n|---|---|---|---|---|---|---|---|";
    t += &"---|".repeat(kinds.len() + n_variants);
    t += "\n";
    for row in &r.rows {
        let s = &row.summary;
        let (paper, ours, under) = match &row.scenario.paper {
            Some(p) => {
                let v = metric(s, &p.metric).unwrap_or(f64::NAN);
                (
                    format!("{:.2} cm ({})", p.value * 100.0, p.source),
                    format!("{:.2} cm", v * 100.0),
                    if v <= p.value { "yes" } else { "**no**" }.to_string(),
                )
            }
            None => (
                "–".into(),
                format!("{:.2} cm", s.mean_load_error_m * 100.0),
                "–".into(),
            ),
        };
        let others: Vec<&Check> = row
            .checks
            .iter()
            .filter(|c| c.kind != CheckKind::Paper)
            .collect();
        let other = if others.is_empty() {
            "–".to_string()
        } else {
            format!(
                "{}/{} passed",
                others.iter().filter(|c| c.passed).count(),
                others.len()
            )
        };
        let _ = write!(
            t,
            "| {} | {} | {} | {paper} | {ours} | {under} | {other} | {} |",
            s.scenario,
            s.plant,
            s.controller,
            if s.diverged { "**yes**" } else { "no" }
        );
        for k in &kinds {
            let c = row.compare.iter().find(|c| c.0 == *k).map(|c| &c.1);
            let _ = write!(t, " {} |", cell(c));
        }
        for i in 0..n_variants {
            let c = row.variants.iter().find(|v| v.0 == i).map(|v| &v.1);
            let _ = write!(t, " {} |", cell(c));
        }
        t += "\n";
    }
    t
}

fn markdown(r: &Report) -> String {
    let mut m = String::from(
        "# qsls validation report\n\nGenerated by `qsls validate`. \"ours\" is the steady-state mean load position error over each scenario's window (`mean_load_error_m`).\n\n",
    );
    m += &table(r);
    m += "\n## Cross-check: the same scenario on the rigid analytic plant\n\n| scenario | MuJoCo | rigid | difference |\n|---|---|---|---|\n";
    for row in r.rows.iter().filter(|r| r.cross.is_some()) {
        let (a, b) = (
            row.summary.mean_load_error_m,
            row.cross.as_ref().unwrap().mean_load_error_m,
        );
        let _ = writeln!(
            m,
            "| {} | {:.3} mm | {:.3} mm | {:.1} % |",
            row.summary.scenario,
            a * 1e3,
            b * 1e3,
            (a - b).abs() / b * 100.0
        );
    }
    m += "\n## Checks\n\n";
    for row in &r.rows {
        for c in &row.checks {
            let _ = writeln!(
                m,
                "- {} — {}: **{}** ({})",
                row.summary.scenario,
                c.name,
                if c.passed { "pass" } else { "FAIL" },
                c.detail
            );
        }
    }
    m += "\n## Runs\n\n";
    for row in &r.rows {
        let name = &row.summary.scenario;
        let _ = writeln!(m, "### {name}\n\n{}\n", row.scenario.description);
        let s = &row.summary;
        let _ = writeln!(
            m,
            "mean / rms / max load error {:.2} / {:.2} / {:.2} cm, mean quadrotor error {:.2} cm, min tension {:.3} N, max cable angle {:.1} deg, max P {:.4}.\n",
            s.mean_load_error_m * 100.0,
            s.rms_load_error_m * 100.0,
            s.max_load_error_m * 100.0,
            s.mean_quad_error_m * 100.0,
            s.min_tension_n,
            s.max_cable_angle_deg,
            s.max_feasibility_p
        );
        for p in ["error", "cable", "estimates", "commands", "path"] {
            let _ = writeln!(m, "![{name} {p}]({name}/{p}.png)");
        }
        m += "\n";
    }
    m
}
