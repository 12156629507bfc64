//! `qsls sweep`: seeded, reproducible, parameters drawn in their ranges, failures counted.

use qsls::scenario::Overrides;
use qsls::sweep::{SweepSpec, Vary};

#[test]
fn sweep_is_reproducible_draws_in_range_and_counts_failures() {
    let vary: Vec<Vary> = vec!["plant.model.m_l=0.04..0.06".parse().unwrap()];
    let sets = vec!["duration_s=10".to_string(), "window_s=[5,10]".to_string()];
    let run = || {
        SweepSpec {
            scenario: "sim-lissajous",
            runs: 6,
            varies: &vary,
            sets: &sets,
            overrides: &Overrides::default(),
            seed: 3,
        }
        .sweep(&|| {})
        .unwrap()
    };
    let (a, b) = (run(), run());
    assert_eq!(a.stats.failures, 0);
    for (x, y) in a.runs.iter().zip(&b.runs) {
        assert_eq!(
            x.mean_load_error_m, y.mean_load_error_m,
            "same seed, same run"
        );
        assert!(x.values[0] >= 0.04 && x.values[0] <= 0.06);
    }
    let seeds: std::collections::HashSet<u64> = a.runs.iter().map(|r| r.seed).collect();
    assert_eq!(seeds.len(), 6, "every run has its own disturbance seed");
    assert!(a.stats.median_mean_load_error_m <= a.stats.p95_mean_load_error_m);
    assert!(a.stats.p95_mean_load_error_m <= a.stats.max_mean_load_error_m);
    // the paper's printed derivatives diverge: every run fails, and says which seed
    let c = SweepSpec {
        scenario: "sim-lissajous",
        runs: 2,
        varies: &[],
        sets: &[
            "controller.kind=\"ude-paper\"".into(),
            "duration_s=10".into(),
            "window_s=[5,10]".into(),
        ],
        overrides: &Overrides::default(),
        seed: 3,
    }
    .sweep(&|| {})
    .unwrap();
    assert_eq!(c.stats.failures, 2);
    assert_eq!(c.stats.failed_seeds.len(), 2);
    assert!("m_l=0.1..0.05".parse::<Vary>().is_err() && "m_l".parse::<Vary>().is_err());
}

use qsls::sweep::{Shard, SweepError, SweepShard, merge, write_shard};

fn small() -> (Vec<Vary>, Vec<String>) {
    (
        vec!["plant.model.m_l=0.04..0.06".parse().unwrap()],
        vec!["duration_s=2".to_string(), "window_s=[1,2]".to_string()],
    )
}

/// Run shard `k` of `n` of the small sweep into `dir` (seed `seed`).
fn shard(dir: &std::path::Path, k: usize, n: usize, seed: u64) {
    let (vary, sets) = small();
    shard_of(dir, &vary, &sets, k, n, seed);
}

/// A 10-run `sim-lissajous` sweep of `vary` with `sets`.
fn ten_runs<'a>(
    vary: &'a [Vary],
    sets: &'a [String],
    overrides: &'a Overrides,
    seed: u64,
) -> SweepSpec<'a> {
    SweepSpec {
        scenario: "sim-lissajous",
        runs: 10,
        varies: vary,
        sets,
        overrides,
        seed,
    }
}

/// What `sweep.json` holds but for the timing.
fn without_timing(s: &qsls::sweep::Sweep) -> serde_json::Value {
    let mut v = serde_json::to_value(s).unwrap();
    v.as_object_mut().unwrap().remove("timing");
    v
}

/// Run shard `k` of `n` of a 10-run `sim-lissajous` sweep into `dir`.
fn shard_of(dir: &std::path::Path, vary: &[Vary], sets: &[String], k: usize, n: usize, seed: u64) {
    let (sweep, timing, runs) = ten_runs(vary, sets, &Overrides::default(), seed)
        .run_runs(Some(Shard::new(k, n).unwrap()), &|| {})
        .unwrap();
    write_shard(
        dir,
        &SweepShard {
            sweep,
            shard: Shard::new(k, n).unwrap(),
            timing,
            runs,
        },
    )
    .unwrap();
}

fn tmp(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("qsls-shards-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn a_sweep_sharded_four_ways_and_merged_equals_the_unsharded_sweep() {
    let (vary, sets) = small();
    let whole = ten_runs(&vary, &sets, &Overrides::default(), 5)
        .sweep(&|| {})
        .unwrap();
    let dir = tmp("merge");
    for k in 0..4 {
        shard(&dir, k, 4, 5);
    }
    let merged = merge(&[dir]).unwrap();
    assert_eq!(merged.identity, whole.identity);
    assert_eq!(merged.stats, whole.stats);
    assert_eq!(merged.runs, whole.runs);
    assert_eq!(
        without_timing(&merged),
        without_timing(&whole),
        "sweep.json equal but for the timing"
    );
}

/// Runs that diverge before their window have no mean error (NaN, `null` in JSON); shards that
/// hold them must merge all the same, into the unsharded sweep's `sweep.json`.
#[test]
fn shards_of_diverged_runs_merge_into_the_unsharded_sweep() {
    let vary: Vec<Vary> = vec!["plant.model.m_l=0.04..0.06".parse().unwrap()];
    let sets: Vec<String> = vec![
        "controller.kind=\"ude-paper\"".into(),
        "duration_s=5".into(),
        "window_s=[4,5]".into(),
    ];
    let whole = ten_runs(&vary, &sets, &Overrides::default(), 7)
        .sweep(&|| {})
        .unwrap();
    assert_eq!(whole.stats.failures, 10);
    assert!(whole.runs.iter().any(|r| r.mean_load_error_m.is_nan()));
    let dir = tmp("diverged");
    for k in 0..3 {
        shard_of(&dir, &vary, &sets, k, 3, 7);
    }
    let merged = merge(&[dir]).unwrap();
    assert_eq!(without_timing(&merged), without_timing(&whole));
}

#[test]
fn merge_refuses_mismatched_missing_and_duplicate_shards_naming_them() {
    // missing
    let dir = tmp("missing");
    for k in [0, 1, 3] {
        shard(&dir, k, 4, 5);
    }
    let e = merge(std::slice::from_ref(&dir)).unwrap_err();
    assert!(matches!(e, SweepError::Shards(_)), "{e:?}");
    let e = e.to_string();
    assert!(
        e.contains("missing shard(s): sweep-shard-2-of-4.json"),
        "{e}"
    );
    // a shard of another sweep (another seed)
    let other = tmp("other");
    shard(&other, 2, 4, 6);
    let e = merge(&[dir.clone(), other.clone()])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("sweep-shard-2-of-4.json is a shard of a different sweep")
            && e.contains("another seed"),
        "{e}"
    );
    // the same shard twice
    let twice = tmp("twice");
    shard(&twice, 1, 4, 5);
    let e = merge(&[dir.clone(), twice.clone()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("shard 1 of 4 twice:"), "{e}");
    // through the CLI: exit code 2 and the message
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_qsls"))
        .args(["sweep-merge", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("missing shard(s): sweep-shard-2-of-4.json")
    );
}

#[test]
fn zero_runs_is_an_error_and_a_bad_shard_is_refused() {
    let (vary, sets) = small();
    let e = SweepSpec {
        scenario: "sim-lissajous",
        runs: 0,
        varies: &vary,
        sets: &sets,
        overrides: &Overrides::default(),
        seed: 1,
    }
    .sweep(&|| {})
    .unwrap_err();
    assert!(matches!(e, SweepError::NoRuns), "{e:?}");
    assert_eq!(e.to_string(), "--runs must be at least 1");
    for bad in ["4/4", "1", "a/b", "0/0"] {
        assert!(
            matches!(bad.parse::<Shard>(), Err(SweepError::Shard(_))),
            "{bad}"
        );
    }
    assert_eq!("3/4".parse::<Shard>().unwrap(), Shard::new(3, 4).unwrap());
}

#[test]
fn the_shard_comes_from_slurm_or_kubernetes_job_array_variables() {
    for (tag, env) in [
        (
            "slurm",
            [
                ("SLURM_ARRAY_TASK_ID", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
            ],
        ),
        (
            "k8s",
            [("JOB_COMPLETION_INDEX", "1"), ("QSLS_SHARD_COUNT", "3")],
        ),
    ] {
        let dir = tmp(tag);
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_qsls"))
            .args([
                "sweep",
                "hover",
                "--runs",
                "5",
                "--set",
                "duration_s=1",
                "--set",
                "window_s=[0,1]",
                "--shard-from-env",
                "--out",
                dir.to_str().unwrap(),
            ])
            .envs(env)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{tag}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let shard: SweepShard = serde_json::from_str(
            &std::fs::read_to_string(dir.join("sweep-shard-1-of-3.json")).unwrap(),
        )
        .unwrap();
        let indices: Vec<usize> = shard.runs.iter().map(|r| r.index).collect();
        assert_eq!(indices, [1, 4], "{tag}: runs with index % 3 == 1");
    }
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_qsls"))
        .args(["sweep", "hover", "--runs", "0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--runs must be at least 1"));
}

/// Start `qsls ARGS`, send it SIGTERM (as Slurm does before it preempts a job) once `journal`
/// holds `lines` result lines, and wait: its exit code, stdout and stderr.
fn interrupted(args: &[&str], journal: &std::path::Path, lines: usize) -> (Option<i32>, String) {
    use std::io::Read;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_qsls"))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    loop {
        let n = std::fs::read_to_string(journal).map_or(0, |t| t.lines().count());
        if n > lines {
            break; // the header and `lines` results
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "qsls ended before {lines} runs were in {}: too fast to interrupt",
            journal.display()
        );
        assert!(
            start.elapsed().as_secs() < 300,
            "no runs reached the journal"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let killed = std::process::Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    (status.code(), err)
}

fn qsls(args: &[String]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_qsls"))
        .args(args)
        .output()
        .unwrap()
}

/// What an interrupted-and-resumed command left: its folder, the uninterrupted command's, the
/// results the journal kept, the resumed command's output.
struct Resumed {
    dir: std::path::PathBuf,
    whole: std::path::PathBuf,
    kept: usize,
    resume: Vec<String>,
    stdout: String,
}

/// Run `args(dir)`, SIGTERM it once `journal` (in `dir`) holds `lines` results of `total`, check
/// that it stopped with code 130 saying how to go on and kept its results, resume it, and run
/// `args(whole)` uninterrupted.
fn interrupt_and_resume(
    tag: &str,
    args: impl Fn(&std::path::Path) -> Vec<String>,
    journal: &str,
    lines: usize,
    total: usize,
) -> Resumed {
    let (dir, whole) = (tmp(tag), tmp(&format!("{tag}-whole")));
    let a = args(&dir);
    let refs: Vec<&str> = a.iter().map(|s| s.as_str()).collect();
    let journal = dir.join(journal);
    let (code, err) = interrupted(&refs, &journal, lines);
    assert_eq!(code, Some(130), "{err}");
    assert!(
        err.contains("interrupted") && err.contains("--resume"),
        "{err}"
    );
    let kept = std::fs::read_to_string(&journal).unwrap().lines().count() - 1;
    assert!((lines..total).contains(&kept), "{kept} of {total} kept");
    let mut resume = a.clone();
    resume.push("--resume".into());
    let resumed = qsls(&resume);
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    assert!(
        !journal.exists(),
        "the journal goes once the results are written"
    );
    assert!(qsls(&args(&whole)).status.success());
    Resumed {
        dir,
        whole,
        kept,
        resume,
        stdout: String::from_utf8_lossy(&resumed.stdout).into_owned(),
    }
}

#[test]
fn a_sweep_stopped_by_sigterm_keeps_its_runs_and_resumed_equals_the_uninterrupted_sweep() {
    let args = |d: &std::path::Path| -> Vec<String> {
        [
            "sweep",
            "exp-lissajous-0.5",
            "--runs",
            "24",
            "--set",
            "duration_s=12",
            "--set",
            "window_s=[6,12]",
            "--vary",
            "plant.model.m_l=0.04..0.07",
            "--out",
            d.to_str().unwrap(),
        ]
        .map(String::from)
        .to_vec()
    };
    // without --resume an interrupted sweep's journal is refused, not overwritten (checked on
    // a journal an interrupt left, before the resume)
    let dir = tmp("sigterm-refused");
    let refs = args(&dir);
    let refs: Vec<&str> = refs.iter().map(|s| s.as_str()).collect();
    let (code, _) = interrupted(&refs, &dir.join("runs.jsonl"), 3);
    assert_eq!(code, Some(130));
    let kept = std::fs::read_to_string(dir.join("runs.jsonl"))
        .unwrap()
        .lines()
        .count()
        - 1;
    let again = qsls(&args(&dir));
    assert_eq!(again.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&again.stderr).contains(&format!("holds {kept} finished runs"))
    );
    assert!(!dir.join("sweep.json").exists());

    let r = interrupt_and_resume("sigterm", args, "runs.jsonl", 3, 24);
    assert!(
        r.stdout
            .contains(&format!("resuming: {} runs kept", r.kept)),
        "{}",
        r.stdout
    );
    let json = |d: &std::path::Path| {
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("sweep.json")).unwrap()).unwrap();
        v.as_object_mut().unwrap().remove("timing");
        v
    };
    assert_eq!(
        json(&r.dir),
        json(&r.whole),
        "sweep.json equal but for the timing"
    );
    // a resume of a complete sweep flies nothing
    let done = qsls(&r.resume);
    assert!(String::from_utf8_lossy(&done.stdout).contains("complete already"));
}

#[test]
fn a_realism_study_stopped_by_sigterm_keeps_its_draws_and_resumed_writes_the_same_draws() {
    let args = |d: &std::path::Path| -> Vec<String> {
        [
            "validate",
            "--only",
            "exp-tether-offset",
            "--plant",
            "rigid",
            "--realism-study",
            "--realism-runs",
            "120",
            "--out",
            d.to_str().unwrap(),
        ]
        .map(String::from)
        .to_vec()
    };
    let r = interrupt_and_resume("realism-sigterm", args, "realism-draws.jsonl", 5, 120);
    let draws = |d: &std::path::Path| {
        std::fs::read_to_string(d.join("exp-tether-offset/realism-draws.json")).unwrap()
    };
    assert_eq!(
        draws(&r.dir),
        draws(&r.whole),
        "realism-draws.json byte for byte"
    );
    for d in [r.dir, r.whole] {
        let _ = std::fs::remove_dir_all(d);
    }
}
