//! `qsls sweep`: one scenario, many runs with random disturbance seeds and parameters drawn
//! uniformly in given ranges, in parallel; statistics, failures with their seeds, a histogram.

use crate::plant::PlantError;
use crate::scenario::{self, Overrides, ScenarioError};
use controller::Choice;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Why a sweep could not run, be written or be merged.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A `--vary` that is no `key=lo..hi` with finite `lo <= hi`.
    #[error("--vary '{spec}': {reason}")]
    Vary { spec: String, reason: String },
    /// A shard that is no `K/N` with `0 <= K < N`, or a cluster environment that names none.
    #[error("{0}")]
    Shard(String),
    #[error("--runs must be at least 1")]
    NoRuns,
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error(transparent)]
    Plant(#[from] PlantError),
    /// A file or folder that could not be read, created or written (`what`: `read`, ...).
    #[error("cannot {what} {path}: {source}")]
    Io {
        what: &'static str,
        path: std::path::PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: not a sweep shard: {source}")]
    NotAShard {
        path: std::path::PathBuf,
        source: serde_json::Error,
    },
    /// Shards that do not make one sweep: of different sweeps, missing, twice, too few runs.
    #[error("{0}")]
    Shards(String),
    #[error(transparent)]
    Journal(#[from] crate::batch::JournalError),
    /// A stop was asked for (SIGINT, SIGTERM) before every run was flown.
    #[error("interrupted: {done} of {total} runs done")]
    Interrupted { done: usize, total: usize },
}

fn io(what: &'static str, path: &Path) -> impl FnOnce(std::io::Error) -> SweepError {
    let path = path.to_path_buf();
    move |source| SweepError::Io { what, path, source }
}

/// `key=lo..hi`: draw `key` uniformly in `[lo, hi]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Vary {
    pub key: String,
    pub lo: f64,
    pub hi: f64,
}

impl std::str::FromStr for Vary {
    type Err = SweepError;
    fn from_str(s: &str) -> Result<Self, SweepError> {
        let bad = |reason: String| SweepError::Vary {
            spec: s.to_string(),
            reason,
        };
        let (key, range) = s
            .split_once('=')
            .ok_or_else(|| bad("expected key=lo..hi".into()))?;
        let (lo, hi) = range
            .split_once("..")
            .ok_or_else(|| bad("expected a range lo..hi".into()))?;
        let num = |x: &str| {
            x.trim()
                .parse::<f64>()
                .map_err(|_| bad(format!("'{x}' is not a number")))
        };
        let (lo, hi) = (num(lo)?, num(hi)?);
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(bad("need finite lo <= hi".into()));
        }
        Ok(Vary {
            key: key.trim().to_string(),
            lo,
            hi,
        })
    }
}

/// One run of a sweep.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct SweepRun {
    pub index: usize,
    /// The disturbance (and sensing) seed.
    pub seed: u64,
    /// The drawn values, in the order of the `--vary` keys.
    pub values: Vec<f64>,
    /// NaN for a run that stopped before its window (JSON `null`).
    #[serde(deserialize_with = "nan_if_null")]
    pub mean_load_error_m: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub min_tension_n: f64,
    pub diverged: bool,
    /// Diverged; or, on the analytic (always taut) plant, the cable would have had to push
    /// (tension ≤ 0). The rigid plants model a slack cable, so slack alone is no failure there.
    pub failed: bool,
}

/// A float that JSON holds as `null` when it is not finite (serde_json writes NaN and ±∞ so),
/// read back as NaN: a shard with a diverged run must merge.
pub(crate) fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// Statistics over the runs that did not fail (deterministic: the same for a sweep run at once
/// or in shards and merged).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct SweepStats {
    pub runs: usize,
    pub failures: usize,
    pub failed_seeds: Vec<u64>,
    pub median_mean_load_error_m: f64,
    pub p95_mean_load_error_m: f64,
    pub max_mean_load_error_m: f64,
    pub min_tension_n: f64,
}

/// How long it took (not part of the results).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct SweepTiming {
    /// Wall time [s]: of this process (of a resumed sweep: the part it flew), or, merged, the
    /// sum over the shards.
    pub wall_time_s: f64,
    /// Runs per second of wall time (the runs this process flew).
    pub runs_per_second: f64,
}

/// What makes two sweeps (or two shards) the same sweep.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct SweepIdentity {
    pub scenario: String,
    pub controller: String,
    pub plant: String,
    /// Seed of the sweep; each run's seed derives from it and the run's index.
    pub seed: u64,
    /// Runs in the whole sweep.
    pub runs: usize,
    pub varies: Vec<Vary>,
    /// The fixed `--set`s.
    pub sets: Vec<String>,
}

/// `sweep.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Sweep {
    #[serde(flatten)]
    pub identity: SweepIdentity,
    pub stats: SweepStats,
    pub timing: SweepTiming,
    pub runs: Vec<SweepRun>,
}

/// Which part of a sweep a process runs: the runs with `index % count == index_of_shard`.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = SweepError;
    /// `K/N`, `0 <= K < N`.
    fn from_str(s: &str) -> Result<Self, SweepError> {
        let bad = || {
            SweepError::Shard(format!(
                "--shard '{s}': expected K/N with 0 <= K < N, e.g. 0/4"
            ))
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            k.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        Shard::new(index, count).map_err(|_| bad())
    }
}

impl Shard {
    pub fn new(index: usize, count: usize) -> Result<Self, SweepError> {
        if count == 0 || index >= count {
            return Err(SweepError::Shard(format!(
                "shard {index} of {count}: need 0 <= K < N"
            )));
        }
        Ok(Shard { index, count })
    }

    /// The shard a cluster's job array gives this process: `SLURM_ARRAY_TASK_ID` and
    /// `SLURM_ARRAY_TASK_COUNT` (Slurm), or `JOB_COMPLETION_INDEX` (a Kubernetes Indexed Job)
    /// with `QSLS_SHARD_COUNT` (set in the manifest to its `completions`).
    pub fn from_env() -> Result<Self, SweepError> {
        Self::env_shard().map_err(SweepError::Shard)?
    }

    fn env_shard() -> Result<Result<Self, SweepError>, String> {
        let var = |k: &str| std::env::var(k).ok();
        let num = |k: &str, v: String| {
            v.trim()
                .parse::<usize>()
                .map_err(|_| format!("{k}='{v}' is not a whole number"))
        };
        let (index, count) = match (var("SLURM_ARRAY_TASK_ID"), var("JOB_COMPLETION_INDEX")) {
            (Some(id), _) => (
                num("SLURM_ARRAY_TASK_ID", id)?,
                num(
                    "SLURM_ARRAY_TASK_COUNT",
                    var("SLURM_ARRAY_TASK_COUNT").ok_or("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not")?,
                )?,
            ),
            (None, Some(id)) => (
                num("JOB_COMPLETION_INDEX", id)?,
                num(
                    "QSLS_SHARD_COUNT",
                    var("QSLS_SHARD_COUNT").ok_or("JOB_COMPLETION_INDEX is set but QSLS_SHARD_COUNT (the Job's completions) is not")?,
                )?,
            ),
            (None, None) => {
                return Err("--shard-from-env: neither SLURM_ARRAY_TASK_ID nor JOB_COMPLETION_INDEX is set".into());
            }
        };
        Ok(Shard::new(index, count))
    }

    /// `sweep-shard-K-of-N.json`.
    pub fn file_name(&self) -> String {
        format!("sweep-shard-{}-of-{}.json", self.index, self.count)
    }
}

/// `sweep-shard-K-of-N.json`: one shard's runs.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepShard {
    pub sweep: SweepIdentity,
    pub shard: Shard,
    pub timing: SweepTiming,
    pub runs: Vec<SweepRun>,
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// The statistics of a whole sweep's runs (in index order).
pub fn stats(runs: &[SweepRun]) -> SweepStats {
    let mut ok: Vec<f64> = runs
        .iter()
        .filter(|r| !r.failed)
        .map(|r| r.mean_load_error_m)
        .collect();
    ok.sort_by(f64::total_cmp);
    SweepStats {
        runs: runs.len(),
        failures: runs.iter().filter(|r| r.failed).count(),
        failed_seeds: runs.iter().filter(|r| r.failed).map(|r| r.seed).collect(),
        median_mean_load_error_m: quantile(&ok, 0.5),
        p95_mean_load_error_m: quantile(&ok, 0.95),
        max_mean_load_error_m: ok.last().copied().unwrap_or(f64::NAN),
        min_tension_n: runs
            .iter()
            .map(|r| r.min_tension_n)
            .fold(f64::INFINITY, f64::min),
    }
}

/// Called once each time a run ends, from whichever worker thread ran it (the CLI's progress
/// bar counts them).
pub type OnRun<'a> = &'a (dyn Fn() + Sync);

/// What a sweep is: its scenario (a built-in name or a JSON file), how many runs, the ranges each
/// run draws from, the `--set`s and overrides applied to every run before the drawn values, and
/// the sweep's seed. Run `i` follows from this and `i` alone.
#[derive(Clone, Copy, Debug)]
pub struct SweepSpec<'a> {
    pub scenario: &'a str,
    pub runs: usize,
    pub varies: &'a [Vary],
    pub sets: &'a [String],
    pub overrides: &'a Overrides,
    pub seed: u64,
}

/// The first line of a sweep's journal (`runs.jsonl`, or `sweep-shard-K-of-N.runs.jsonl`):
/// what must match for `--resume` to go on with it.
#[derive(Serialize)]
struct JournalHeader<'a> {
    sweep: &'a SweepIdentity,
    shard: Option<Shard>,
}

/// The journal file of a sweep (or of one shard) in `dir`: each finished run's line, kept until
/// the sweep's own file is written (see [`crate::batch`]).
pub fn journal_path(dir: &Path, shard: Option<Shard>) -> std::path::PathBuf {
    match shard {
        None => dir.join("runs.jsonl"),
        Some(s) => dir.join(s.file_name().replace(".json", ".runs.jsonl")),
    }
}

/// The file a finished sweep (or shard) leaves in `dir`, if it is there and of the sweep
/// `identity` describes: `--resume` of a sweep already complete flies nothing.
pub fn finished_file(
    dir: &Path,
    shard: Option<Shard>,
    identity: &SweepIdentity,
) -> Option<std::path::PathBuf> {
    let path = match shard {
        None => dir.join("sweep.json"),
        Some(s) => dir.join(s.file_name()),
    };
    let text = std::fs::read_to_string(&path).ok()?;
    // (sweep.json holds `runs` twice, the count and the list, as flattened: read around it)
    #[derive(Deserialize)]
    struct Head {
        scenario: String,
        controller: String,
        plant: String,
        seed: u64,
        varies: Vec<Vary>,
        sets: Vec<String>,
        stats: Count,
    }
    #[derive(Deserialize)]
    struct Count {
        runs: usize,
    }
    let same = match shard {
        None => serde_json::from_str::<Head>(&text).is_ok_and(|h| {
            &SweepIdentity {
                scenario: h.scenario,
                controller: h.controller,
                plant: h.plant,
                seed: h.seed,
                runs: h.stats.runs,
                varies: h.varies,
                sets: h.sets,
            } == identity
        }),
        Some(k) => serde_json::from_str::<SweepShard>(&text)
            .is_ok_and(|s| &s.sweep == identity && s.shard == k),
    };
    same.then_some(path)
}

/// How a journaled sweep (or shard) ended.
pub enum Flown {
    /// Every run, in index order, and this process's timing.
    Complete {
        identity: SweepIdentity,
        timing: SweepTiming,
        runs: Vec<SweepRun>,
    },
    /// A stop was asked for ([`crate::batch::request_stop`]): `done` of `total` runs are
    /// finished and in the journal.
    Interrupted { done: usize, total: usize },
}

impl SweepSpec<'_> {
    /// What this sweep is (checks the scenario, the `--set`s and `runs`).
    pub fn identity(&self) -> Result<SweepIdentity, SweepError> {
        if self.runs == 0 {
            return Err(SweepError::NoRuns);
        }
        let base = scenario::load_with(self.scenario, self.sets, self.overrides)?;
        Ok(SweepIdentity {
            scenario: self.scenario.to_string(),
            controller: base.controller.kind.name().to_string(),
            plant: base.plant.kind.name().to_string(),
            seed: self.seed,
            runs: self.runs,
            varies: self.varies.to_vec(),
            sets: self.sets.to_vec(),
        })
    }

    /// Open the journal of this sweep (or shard) in `dir`: new, or with `resume` the one an
    /// interrupted run left (refused if it is another sweep's); without `resume` an
    /// interrupted run's journal is refused rather than lost.
    pub fn open_journal(
        &self,
        dir: &Path,
        shard: Option<Shard>,
        resume: bool,
    ) -> Result<crate::batch::Journal<SweepRun>, SweepError> {
        let identity = self.identity()?;
        let header = JournalHeader {
            sweep: &identity,
            shard,
        };
        Ok(crate::batch::Journal::open(
            &journal_path(dir, shard),
            &header,
            resume,
        )?)
    }

    /// Fly the sweep's runs (all of them, or the shard's) in parallel, those the `journal`
    /// holds excepted, each recorded in it as it ends. Starts no new run once a stop was asked
    /// for. An error for a bad scenario, key or value, or `runs = 0`.
    pub fn fly(
        &self,
        shard: Option<Shard>,
        journal: Option<&crate::batch::Journal<SweepRun>>,
        on_run: OnRun,
    ) -> Result<Flown, SweepError> {
        let identity = self.identity()?;
        let indices = self.indices(shard);
        let start = std::time::Instant::now();
        let flown_before = journal.map_or(0, |j| j.found().len());
        // the journal is keyed by the position in `indices` (the shard's own numbering)
        let outcome = match journal {
            Some(j) => crate::batch::run(&indices, j, |&i| self.one_run(i), on_run)?,
            None => crate::batch::run_plain(&indices, |&i| self.one_run(i), on_run)?,
        };
        let wall = start.elapsed().as_secs_f64();
        Ok(match outcome {
            crate::batch::Outcome::Complete(runs) => Flown::Complete {
                identity,
                timing: SweepTiming {
                    wall_time_s: wall,
                    runs_per_second: (runs.len() - flown_before) as f64 / wall,
                },
                runs,
            },
            crate::batch::Outcome::Interrupted { done, total } => Flown::Interrupted {
                done: done.len(),
                total,
            },
        })
    }

    /// Run the sweep's runs (all of them, or the shard's), in parallel, with no journal. An
    /// error for a bad scenario, key or value, or `runs = 0`.
    pub fn run_runs(
        &self,
        shard: Option<Shard>,
        on_run: OnRun,
    ) -> Result<(SweepIdentity, SweepTiming, Vec<SweepRun>), SweepError> {
        match self.fly(shard, None, on_run)? {
            Flown::Complete {
                identity,
                timing,
                runs,
            } => Ok((identity, timing, runs)),
            Flown::Interrupted { done, total } => Err(SweepError::Interrupted { done, total }),
        }
    }

    /// The runs a shard (or the whole sweep) holds, by index.
    pub fn indices(&self, shard: Option<Shard>) -> Vec<usize> {
        (0..self.runs)
            .filter(|i| shard.is_none_or(|s| i % s.count == s.index))
            .collect()
    }

    /// Run `i` of the sweep: its seeds and drawn values follow from the sweep's seed and `i`
    /// alone.
    fn one_run(&self, i: usize) -> Result<SweepRun, SweepError> {
        let seed = self.seed.wrapping_mul(1_000_003).wrapping_add(i as u64);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let values: Vec<f64> = self
            .varies
            .iter()
            .map(|v| v.lo + (v.hi - v.lo) * rng.random::<f64>())
            .collect();
        let mut run_sets = self.sets.to_vec();
        run_sets.push(format!("disturbance.seed={seed}"));
        run_sets.push(format!("sensing.seed={}", seed ^ 0x5eed));
        for (v, x) in self.varies.iter().zip(&values) {
            run_sets.push(format!("{}={x}", v.key));
        }
        let s = scenario::load_with(self.scenario, &run_sets, self.overrides)?;
        let out = s.run()?;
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
    }

    /// Run the whole sweep.
    pub fn sweep(&self, on_run: OnRun) -> Result<Sweep, SweepError> {
        let (identity, timing, runs) = self.run_runs(None, on_run)?;
        Ok(Sweep {
            identity,
            stats: stats(&runs),
            timing,
            runs,
        })
    }
}

/// Write one shard's `sweep-shard-K-of-N.json` into `dir`; returns its path.
pub fn write_shard(dir: &Path, s: &SweepShard) -> Result<std::path::PathBuf, SweepError> {
    std::fs::create_dir_all(dir).map_err(io("create", dir))?;
    let path = dir.join(s.shard.file_name());
    write_json(&path, s)?;
    Ok(path)
}

/// `value` as pretty JSON into `path`.
fn write_json(path: &Path, value: &impl Serialize) -> Result<(), SweepError> {
    let text = serde_json::to_string_pretty(value).map_err(std::io::Error::other);
    text.and_then(|t| std::fs::write(path, t + "\n"))
        .map_err(io("write", path))
}

/// Merge the shards found in `dirs` (every `sweep-shard-*.json`) into the sweep they are parts
/// of. Refused, naming the file: shards of different sweeps (scenario, seed, ranges, runs, N),
/// a shard missing, a shard twice.
pub fn merge(dirs: &[std::path::PathBuf]) -> Result<Sweep, SweepError> {
    let mut shards: Vec<(std::path::PathBuf, SweepShard)> = Vec::new();
    for dir in dirs {
        let entries = std::fs::read_dir(dir).map_err(io("read", dir))?;
        let mut paths: Vec<_> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with("sweep-shard-") && n.ends_with(".json"))
            })
            .collect();
        paths.sort();
        for p in paths {
            let text = std::fs::read_to_string(&p).map_err(io("read", &p))?;
            let shard: SweepShard =
                serde_json::from_str(&text).map_err(|source| SweepError::NotAShard {
                    path: p.clone(),
                    source,
                })?;
            shards.push((p, shard));
        }
    }
    let Some((first_path, first)) = shards.first() else {
        return Err(SweepError::Shards(format!(
            "no sweep-shard-*.json in {}",
            dirs.iter()
                .map(|d| d.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    };
    let (identity, count) = (first.sweep.clone(), first.shard.count);
    let mut seen: Vec<Option<&std::path::PathBuf>> = vec![None; count];
    for (p, s) in &shards {
        if s.sweep != identity || s.shard.count != count {
            let what = if s.shard.count != count {
                format!("{} shards, not {count}", s.shard.count)
            } else {
                let (a, b) = (&s.sweep, &identity);
                let field = if a.scenario != b.scenario {
                    "scenario"
                } else if a.seed != b.seed {
                    "seed"
                } else if a.runs != b.runs {
                    "runs"
                } else if a.varies != b.varies {
                    "ranges (--vary)"
                } else if a.sets != b.sets {
                    "--set"
                } else if a.controller != b.controller {
                    "controller"
                } else {
                    "plant"
                };
                format!("another {field}")
            };
            return Err(SweepError::Shards(format!(
                "{} is a shard of a different sweep than {} ({what})",
                p.display(),
                first_path.display()
            )));
        }
        match seen[s.shard.index] {
            Some(other) => {
                return Err(SweepError::Shards(format!(
                    "shard {} of {count} twice: {} and {}",
                    s.shard.index,
                    other.display(),
                    p.display()
                )));
            }
            None => seen[s.shard.index] = Some(p),
        }
    }
    let missing: Vec<String> = (0..count)
        .filter(|&k| seen[k].is_none())
        .map(|k| Shard { index: k, count }.file_name())
        .collect();
    if !missing.is_empty() {
        return Err(SweepError::Shards(format!(
            "missing shard(s): {}",
            missing.join(", ")
        )));
    }
    let mut runs: Vec<SweepRun> = shards.iter().flat_map(|(_, s)| s.runs.clone()).collect();
    runs.sort_by_key(|r| r.index);
    if runs.len() != identity.runs || runs.iter().enumerate().any(|(i, r)| r.index != i) {
        return Err(SweepError::Shards(format!(
            "the shards hold {} runs, not the sweep's {} (indices 0..{})",
            runs.len(),
            identity.runs,
            identity.runs
        )));
    }
    let wall: f64 = shards.iter().map(|(_, s)| s.timing.wall_time_s).sum();
    Ok(Sweep {
        stats: stats(&runs),
        timing: SweepTiming {
            wall_time_s: wall,
            runs_per_second: runs.len() as f64 / wall,
        },
        identity,
        runs,
    })
}

/// The one-table summary.
pub fn summary_table(s: &Sweep) -> String {
    let st = &s.stats;
    format!(
        "| scenario | plant | controller | runs | failures | median | p95 | max | min tension | runs/s |\n|---|---|---|---|---|---|---|---|---|---|\n| {} | {} | {} | {} | {} | {:.2} cm | {:.2} cm | {:.2} cm | {:.3} N | {:.1} |\n{}",
        s.identity.scenario,
        s.identity.plant,
        s.identity.controller,
        st.runs,
        st.failures,
        st.median_mean_load_error_m * 100.0,
        st.p95_mean_load_error_m * 100.0,
        st.max_mean_load_error_m * 100.0,
        st.min_tension_n,
        s.timing.runs_per_second,
        if st.failed_seeds.is_empty() {
            String::new()
        } else {
            format!("failed seeds: {:?}\n", st.failed_seeds)
        }
    )
}

/// Write `sweep.json` into `dir` (`qsls::plot::sweep_histogram` draws its histogram).
pub fn write(dir: &Path, s: &Sweep) -> Result<(), SweepError> {
    std::fs::create_dir_all(dir).map_err(io("create", dir))?;
    write_json(&dir.join("sweep.json"), s)
}
