//! `qsls validate --realism-study`: what each of the lab's imperfections costs each experiment
//! (the ideal loop, each effect alone at its lab value, all of them), and a predicted band of
//! the mean load error from a Monte-Carlo over the lab profile's ranges (docs/realism.md).

use crate::plot::realism_bars;
use crate::realism::{Effect, Realism};
use crate::runner::Summary;
use crate::scenario::{self, Overrides, Scenario};
use crate::validate::{Check, metric, scenario_names};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::Path;

/// The Monte-Carlo's percentiles of one experiment's metric [m], over the runs that flew.
#[derive(Clone, Debug)]
pub struct Band {
    pub runs: usize,
    pub failures: usize,
    pub p5: f64,
    pub median: f64,
    pub p95: f64,
}

/// One experiment's study.
#[derive(Clone, Debug)]
pub struct StudyRow {
    pub scenario: Scenario,
    /// `ideal`, each [`Effect`] alone (in [`Effect::ALL`]'s order), `lab` (all of them).
    pub cases: Vec<(String, Summary)>,
    /// The scenario's own checks flown with the whole lab profile.
    pub lab_checks: Vec<Check>,
    pub band: Option<Band>,
    /// The bar chart's file name in the scenario's folder.
    pub chart: String,
    /// Which drawn parameter the failures follow: for each, the share of failed runs among the
    /// draws in the upper half of its range and in the lower half.
    pub failure_split: Vec<(String, f64, f64)>,
}

/// One Monte-Carlo draw and how it flew (`DIR/NAME/realism-draws.json`).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Draw {
    pub realism: Realism,
    pub drag_quad_kg_m: f64,
    pub drag_load_kg_m: f64,
    pub diverged: bool,
    /// The scenario's metric [m] (NaN where diverged; JSON `null`).
    #[serde(deserialize_with = "crate::sweep::nan_if_null")]
    pub metric: f64,
}

/// The journal of the study's draws (see [`crate::batch`]): `DIR/realism-draws.jsonl`, each
/// draw's line as it ends, removed when the study is written.
pub const JOURNAL: &str = "realism-draws.jsonl";

/// The first line of the draws' journal: what must match for `--resume` to go on with it.
#[derive(serde::Serialize)]
struct JournalHeader<'a> {
    experiments: &'a [&'a str],
    runs: usize,
    seed: u64,
    sets: &'a [String],
    /// FNV-1a of the drawn scenarios as JSON: any other draw (another build's lab ranges,
    /// another `--plant`) is another study.
    scenarios_fnv1a: String,
}

/// 64-bit FNV-1a of `bytes`, as hex (a stable digest: the same on every build and machine).
fn fnv1a(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// How the study ended.
pub enum Studied {
    Complete(Vec<StudyRow>),
    /// A stop was asked for: `done` of `total` draws are finished and in the journal.
    Interrupted {
        done: usize,
        total: usize,
        journal: std::path::PathBuf,
    },
}

impl Draw {
    /// The drawn parameters by name with their ranges (one bias axis stands for the three).
    fn parameters(&self) -> Vec<(&'static str, f64, crate::realism::Range)> {
        let r = &self.realism;
        let g = &crate::realism::LAB_RANGES;
        vec![
            ("mocap latency", r.mocap_latency_s, g.mocap_latency_s),
            (
                "mocap noise",
                r.mocap_position_noise_m.unwrap_or(0.0),
                g.mocap_position_noise_m,
            ),
            ("thrust map", r.thrust_scale, g.thrust_scale),
            ("battery sag", r.battery_sag_per_min, g.battery_sag_per_min),
            (
                "rotor lag",
                r.motor_time_constant_s.unwrap_or(0.0),
                g.motor_time_constant_s,
            ),
            ("rotor drag", r.rotor_drag_n_s_m, g.rotor_drag_n_s_m),
            ("quad drag", self.drag_quad_kg_m, g.drag_quad_kg_m),
            ("load drag", self.drag_load_kg_m, g.drag_load_kg_m),
            ("gyro bias x", r.gyro_bias_rad_s[0], g.gyro_bias_rad_s),
            ("gyro noise", r.gyro_noise_rad_s, g.gyro_noise_rad_s),
            ("command delay", r.command_delay_s, g.command_delay_s),
        ]
    }
}

/// For each drawn parameter: the failure share in the upper and the lower half of its range.
fn failure_split(draws: &[Draw]) -> Vec<(String, f64, f64)> {
    let Some(first) = draws.first() else {
        return Vec::new();
    };
    (0..first.parameters().len())
        .map(|i| {
            let (mut up, mut up_failed, mut down, mut down_failed) = (0, 0, 0, 0);
            let mut name = "";
            for d in draws {
                let (n, v, r) = d.parameters()[i];
                name = n;
                if v > (r.lo + r.hi) / 2.0 {
                    up += 1;
                    up_failed += d.diverged as usize;
                } else {
                    down += 1;
                    down_failed += d.diverged as usize;
                }
            }
            let share = |f: usize, n: usize| {
                if n == 0 {
                    f64::NAN
                } else {
                    f as f64 / n as f64
                }
            };
            (
                name.to_string(),
                share(up_failed, up),
                share(down_failed, down),
            )
        })
        .collect()
}

impl StudyRow {
    /// The scenario's metric (the paper's, else the mean load error) of a case [m].
    pub fn value(&self, s: &Summary) -> f64 {
        match &self.scenario.paper {
            Some(p) => metric(s, &p.metric).unwrap_or(f64::NAN),
            None => s.mean_load_error_m,
        }
    }
}

/// The case names of [`StudyRow::cases`].
pub fn case_names() -> Vec<String> {
    let mut names = vec!["ideal".to_string()];
    names.extend(Effect::ALL.iter().map(|e| e.name().to_string()));
    names.push("lab (all)".into());
    names
}

/// `p`-th percentile (0-100) of sorted values, linear between ranks.
fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let x = p / 100.0 * (sorted.len() - 1) as f64;
    let (i, f) = (x.floor() as usize, x - x.floor());
    let j = (i + 1).min(sorted.len() - 1);
    sorted[i] + (sorted[j] - sorted[i]) * f
}

/// Fly the study for every `exp-*` scenario (`only`: a subset) with `sets` applied, `runs`
/// Monte-Carlo draws each from `seed`; write each experiment's bar chart into
/// `out/<scenario>/realism.png`. Each draw's result reaches `out/realism-draws.jsonl` as it ends;
/// with `resume` the draws an interrupted study left there are kept and not flown again (the
/// cases are few and flown again). Starts no new run once a stop was asked for
/// ([`crate::batch::request_stop`]).
#[allow(clippy::too_many_arguments)]
pub fn study(
    out: &Path,
    overrides: &Overrides,
    sets: &[String],
    only: &[String],
    runs: usize,
    seed: u64,
    progress: bool,
    resume: bool,
) -> Result<Studied, String> {
    let names: Vec<&str> = scenario_names()
        .into_iter()
        .filter(|n| n.starts_with("exp-"))
        .filter(|n| only.is_empty() || only.iter().any(|o| o == n))
        .collect();
    let lab = Realism::lab();
    // the cases (k, i, scenario) and the draws (k, scenario), planned before anything flies
    let mut cases: Vec<(usize, usize, Scenario)> = Vec::new();
    let mut planned: Vec<(usize, Scenario)> = Vec::new();
    for (k, name) in names.iter().enumerate() {
        let base = scenario::load_with(name, sets, overrides).map_err(|e| e.to_string())?;
        let mut realisms = vec![Realism {
            seed: lab.seed,
            ..Realism::default()
        }];
        realisms.extend(Effect::ALL.iter().map(|e| Realism::only(*e, &lab)));
        realisms.push(lab.clone());
        for (i, r) in realisms.into_iter().enumerate() {
            let mut s = base.clone();
            s.realism = r;
            cases.push((k, i, s));
        }
        // the draws, in order, before anything flies: reproducible from the seed
        let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_add(1_000_003 * k as u64));
        // (the drag coefficients a draw sets travel in its scenario's disturbance)
        for _ in 0..runs {
            let mut s = base.clone();
            let (r, quad, load) = Realism::draw(&mut rng);
            s.realism = r;
            s.disturbance.drag_quad_kg_m = quad;
            s.disturbance.drag_load_kg_m = load;
            s.disturbance.seed = rng.random();
            s.sensing.seed = rng.random();
            planned.push((k, s));
        }
    }
    let journal = if runs > 0 {
        let drawn: Vec<&Scenario> = planned.iter().map(|(_, s)| s).collect();
        let json = serde_json::to_vec(&drawn).map_err(|e| e.to_string())?;
        let header = JournalHeader {
            experiments: &names,
            runs,
            seed,
            sets,
            scenarios_fnv1a: fnv1a(&json),
        };
        Some(
            crate::batch::Journal::<Draw>::open(&out.join(JOURNAL), &header, resume)
                .map_err(|e| e.to_string())?,
        )
    } else {
        None
    };
    let todo = cases.len() + crate::batch::remaining(planned.len(), journal.as_ref());
    let bar = crate::plot::progress_bar(
        todo,
        progress,
        "{bar:40} {pos}/{len} realism runs [{elapsed} < {eta}]",
    )?;
    let on_done = || bar.inc(1);
    let last_case = Effect::ALL.len() + 1;
    let flown_cases = crate::batch::run_plain(
        &cases,
        |(_, i, s)| -> Result<FlownCase, String> {
            let run = s.run().map_err(|e| format!("{}: {e}", s.name))?;
            let checks = if *i == last_case {
                crate::validate::checks(s, &run)
            } else {
                Vec::new()
            };
            Ok(FlownCase {
                summary: run.summary,
                checks,
            })
        },
        &on_done,
    );
    let fly_draw = |(_, s): &(usize, Scenario)| -> Result<Draw, Failed> {
        let summary = s
            .run()
            .map_err(|e| Failed(format!("{}: {e}", s.name)))?
            .summary;
        let value = if summary.diverged {
            f64::NAN
        } else {
            match &s.paper {
                Some(p) => metric(&summary, &p.metric).unwrap_or(f64::NAN),
                None => summary.mean_load_error_m,
            }
        };
        Ok(Draw {
            realism: s.realism.clone(),
            drag_quad_kg_m: s.disturbance.drag_quad_kg_m,
            drag_load_kg_m: s.disturbance.drag_load_kg_m,
            diverged: summary.diverged,
            metric: value,
        })
    };
    // the draws only once the cases have all flown (a stop asked for during the cases flies
    // no draw)
    let flown_draws = match (&flown_cases, &journal) {
        (Ok(crate::batch::Outcome::Complete(_)), Some(j)) => {
            Some(crate::batch::run(&planned, j, fly_draw, &on_done).map_err(|e| e.0))
        }
        (Ok(crate::batch::Outcome::Complete(_)), None) => {
            Some(Ok(crate::batch::Outcome::Complete(Vec::new())))
        }
        _ => None,
    };
    bar.finish_and_clear();
    // (the journal is always `out/realism-draws.jsonl`)
    let interrupted = |done: usize| {
        Ok(Studied::Interrupted {
            done,
            total: planned.len(),
            journal: out.join(JOURNAL),
        })
    };
    let flown_cases = match flown_cases? {
        crate::batch::Outcome::Complete(c) => c,
        crate::batch::Outcome::Interrupted { .. } => {
            return interrupted(journal.as_ref().map_or(0, |j| j.found().len()));
        }
    };
    let flown_draws = match flown_draws.expect("flown once the cases are complete")? {
        crate::batch::Outcome::Complete(d) => d,
        crate::batch::Outcome::Interrupted { done, .. } => {
            return interrupted(done.len());
        }
    };
    let mut rows: Vec<StudyRow> = Vec::new();
    let mut draws: Vec<Vec<Draw>> = vec![Vec::new(); names.len()];
    let labels = case_names();
    for ((k, i, s), case) in cases.into_iter().zip(flown_cases) {
        if rows.len() <= k {
            rows.push(StudyRow {
                scenario: Scenario {
                    realism: Realism::default(),
                    ..s
                },
                cases: Vec::new(),
                lab_checks: Vec::new(),
                band: None,
                chart: "realism.png".into(),
                failure_split: Vec::new(),
            });
        }
        rows[k].cases.push((labels[i].clone(), case.summary));
        if i == last_case {
            rows[k].lab_checks = case.checks;
        }
    }
    for ((k, _), d) in planned.iter().zip(flown_draws) {
        draws[*k].push(d);
    }
    for (row, draws) in rows.iter_mut().zip(draws) {
        if runs > 0 {
            let mut values: Vec<f64> = draws
                .iter()
                .filter(|d| !d.diverged)
                .map(|d| d.metric)
                .collect();
            values.sort_by(|a, b| a.total_cmp(b));
            row.band = Some(Band {
                runs: draws.len(),
                failures: draws.iter().filter(|d| d.diverged).count(),
                p5: percentile(&values, 5.0),
                median: percentile(&values, 50.0),
                p95: percentile(&values, 95.0),
            });
            row.failure_split = failure_split(&draws);
        }
        let dir = out.join(&row.scenario.name);
        std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        if runs > 0 {
            let json = serde_json::to_string_pretty(&draws).map_err(|e| e.to_string())?;
            let f = dir.join("realism-draws.json");
            std::fs::write(&f, json + "\n").map_err(|e| format!("{}: {e}", f.display()))?;
        }
        let values: Vec<f64> = row
            .cases
            .iter()
            .map(|(_, s)| {
                if s.diverged {
                    f64::INFINITY
                } else {
                    row.value(s) * 1e3
                }
            })
            .collect();
        realism_bars(
            &dir.join(&row.chart),
            &format!(
                "{}: mean load error, ideal, each imperfection alone, all (lab)",
                row.scenario.name
            ),
            &labels,
            &values,
        )?;
    }
    if let Some(j) = journal {
        j.finish().map_err(|e| e.to_string())?;
    }
    Ok(Studied::Complete(rows))
}

/// Why a draw did not fly, or its result could not be kept.
struct Failed(String);

impl From<crate::batch::JournalError> for Failed {
    fn from(e: crate::batch::JournalError) -> Self {
        Failed(e.to_string())
    }
}

/// A case of the study, flown.
struct FlownCase {
    summary: Summary,
    checks: Vec<Check>,
}

#[cfg(test)]
mod tests {
    use super::percentile;

    #[test]
    fn percentiles_interpolate_between_ranks() {
        let v: Vec<f64> = (0..=100).map(|i| i as f64).collect();
        assert_eq!(percentile(&v, 5.0), 5.0);
        assert_eq!(percentile(&v, 50.0), 50.0);
        assert_eq!(percentile(&[1.0, 2.0], 50.0), 1.5);
        assert!(percentile(&[], 50.0).is_nan());
    }
}
