//! `qsls`: run the paper's scenarios from the command line.

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{Parser, Subcommand};
use controller::{Choice, LawKind};
use qsls::scenario::{self, Overrides, PlantKind};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "qsls",
    version,
    about = "UDE-based robust control of a quadrotor with a cable-slung load: simulate the paper's scenarios"
)]
struct Cli {
    #[command(subcommand)]
    command: Cmd,
}

/// `--plant` and `--controller`: every choice of a [`Choice`] set, with its help line.
fn choice_parser<T: Choice + Send + Sync>() -> impl TypedValueParser<Value = T> {
    PossibleValuesParser::new(
        T::ALL
            .iter()
            .map(|c| PossibleValue::new(c.name()).help(c.help())),
    )
    .map(|s| T::from_name(&s).expect("clap accepts only the possible values"))
}

/// The typed overrides every command that flies scenarios takes.
#[derive(clap::Args, Clone)]
struct Fly {
    /// Which plant flies it (overrides `plant.kind`).
    #[arg(long, value_parser = choice_parser::<PlantKind>())]
    plant: Option<PlantKind>,
    /// Which controller flies it (overrides `controller.kind`).
    #[arg(long, value_parser = choice_parser::<LawKind>())]
    controller: Option<LawKind>,
    /// The lab's imperfections of sensing and actuation: `ideal` (none) or `lab`
    /// (docs/realism.md); `--set realism.FIELD=...` changes one of them.
    #[arg(long, value_parser = ["ideal", "lab"])]
    realism: Option<String>,
}

impl Fly {
    fn overrides(&self) -> Overrides {
        Overrides {
            plant: self.plant,
            controller: self.controller,
            realism: self.realism.as_deref().map(|r| match r {
                "lab" => qsls::realism::Profile::Lab,
                _ => qsls::realism::Profile::Ideal,
            }),
        }
    }
}

#[derive(Subcommand)]
enum Cmd {
    /// List the built-in scenarios.
    List,
    /// Run the paper's sim-* and exp-* scenarios, check them against the paper, cross-check the
    /// MuJoCo runs on the rigid plant, plot them, and write DIR/report.md and DIR/report.html.
    /// Exit code 0 only if every scenario ran without divergence.
    Validate {
        #[arg(long, default_value = "out/validation")]
        out: PathBuf,
        #[command(flatten)]
        fly: Fly,
        /// Also fly every scenario with each baseline controller and each of the default law's
        /// variants, and add a column for each.
        #[arg(long)]
        compare: bool,
        /// Also render a 16 s clip of each run (`qsls animate`) into the report.
        #[arg(long)]
        videos: bool,
        /// Only these scenarios (comma-separated).
        #[arg(long, value_delimiter = ',', value_name = "NAME,...")]
        only: Vec<String>,
        /// Also fly each exp-* with the lab's imperfections (docs/realism.md): ideal, each alone,
        /// all; and a Monte-Carlo over the lab profile's ranges for a predicted band.
        #[arg(long)]
        realism_study: bool,
        /// Monte-Carlo runs per experiment of the realism study.
        #[arg(long, default_value_t = 100)]
        realism_runs: usize,
        /// Seed of the realism study's Monte-Carlo draws.
        #[arg(long, default_value_t = 22)]
        realism_seed: u64,
        /// Override a field of every scenario flown, e.g.
        /// `controller.options.attitude_prediction=off`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Go on with an interrupted realism study: keep the draws DIR/realism-draws.jsonl holds
        /// and fly only the rest (the scenarios and the study's cases are flown again).
        #[arg(long)]
        resume: bool,
    },
    /// Many runs of one scenario with random disturbance seeds and parameters drawn uniformly in
    /// ranges, in parallel; writes DIR/sweep.json and DIR/histogram.png, prints the statistics.
    Sweep {
        scenario: String,
        #[arg(long, default_value_t = 100)]
        runs: usize,
        /// `key=lo..hi`, e.g. `plant.model.m_l=0.03..0.08` (repeatable).
        #[arg(long = "vary", value_name = "KEY=LO..HI")]
        varies: Vec<qsls::sweep::Vary>,
        #[command(flatten)]
        fly: Fly,
        /// Fixed overrides applied to every run.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Seed of the sweep (each run's seed derives from it).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        #[arg(long)]
        out: Option<PathBuf>,
        /// Run only the runs with `index % N == K` and write DIR/sweep-shard-K-of-N.json
        /// (merge the shards with `qsls sweep-merge`).
        #[arg(long, value_name = "K/N", conflicts_with = "shard_from_env")]
        shard: Option<qsls::sweep::Shard>,
        /// Take the shard from a job array: SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT, or
        /// JOB_COMPLETION_INDEX and QSLS_SHARD_COUNT (a Kubernetes Indexed Job).
        #[arg(long)]
        shard_from_env: bool,
        /// Go on with a sweep that was interrupted (SIGINT, SIGTERM, a kill): fly only the runs
        /// its journal (DIR/runs.jsonl, DIR/sweep-shard-K-of-N.runs.jsonl) does not hold. With
        /// no journal in DIR it is an ordinary sweep, so a re-submitted job may always pass it.
        #[arg(long)]
        resume: bool,
    },
    /// Merge the shards of a sharded sweep (every DIR/sweep-shard-*.json) into the sweep.json
    /// and histogram.png the unsharded sweep writes. Refuses shards of different sweeps, a
    /// missing or a duplicate shard, naming it (exit code 2).
    SweepMerge {
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output folder [default: the first DIR].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Re-plot a run from DIR/timeseries.csv (and DIR/summary.json for the window).
    Plot { dir: PathBuf },
    /// Write the MuJoCo model of a scenario's plant (`qsls.xml`) and a scene that includes it
    /// (`scene.xml`), for `python -m mujoco.viewer --mjcf DIR/scene.xml`.
    Mjcf {
        /// Output folder.
        #[arg(long, default_value = "out/mjcf")]
        out: PathBuf,
        /// Scenario whose plant parameters to use [default: hover, the paper's vehicle].
        #[arg(long, default_value = "hover")]
        scenario: String,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
    /// Linearise a scenario's sampled closed loop about its hover (rigid-body plant, rate loop,
    /// motors, the controller's filters, over one control period, by central differences): the
    /// largest eigenvalue magnitude (stable below 1), its mode, and the gain margin of each UDE
    /// bandwidth. Exit code 0 when stable, 1 when not.
    Stability {
        /// Built-in scenario name or path to a scenario JSON file.
        scenario: String,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        #[command(flatten)]
        fly: Fly,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Run one scenario (a built-in name or a JSON file) and write its time series and summary.
    Run {
        /// Built-in scenario name (see `qsls list`) or path to a scenario JSON file.
        scenario: String,
        /// Output folder [default: out/<scenario name>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a scenario field by its dotted path, e.g. `controller.gains.k_l=5`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        #[command(flatten)]
        fly: Fly,
        /// Write every N-th control step to timeseries.csv (the summary is over all of them).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
        log_every: u64,
        /// Also write flight.mp4 beside the run (`qsls animate` with its defaults).
        #[arg(long)]
        animate: bool,
    },
    /// Replay a run's logged states in MuJoCo's offscreen renderer into a video (the Python
    /// package's `qsls.animate`, run by the Python in .venv or $QSLS_PYTHON).
    Animate {
        /// A folder `qsls run` wrote (timeseries.csv and scenario.json).
        run_dir: PathBuf,
        /// Video file: .mp4, .webm or .gif [default: RUN_DIR/flight.mp4].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Frames per second of the video.
        #[arg(long, default_value_t = 30.0)]
        fps: f64,
        /// Simulated seconds per second of video.
        #[arg(long, default_value_t = 1.0)]
        speed: f64,
        /// Frame size, WIDTHxHEIGHT.
        #[arg(long, default_value = "1280x720")]
        size: String,
        /// `follow` the load, or a `fixed` view of the whole reference.
        #[arg(long, default_value = "follow", value_parser = ["follow", "fixed"])]
        camera: String,
        /// First simulated second to show [default: the log's start].
        #[arg(long)]
        start: Option<f64>,
        /// Last simulated second to show [default: the log's end].
        #[arg(long)]
        end: Option<f64>,
    },
}

/// How a command failed: bad input (a bad scenario, key or value: exit 2) or anything else
/// (exit 1).
enum Failure {
    BadInput(String),
    Other(String),
}

impl Failure {
    fn bad(e: impl std::fmt::Display) -> Failure {
        Failure::BadInput(e.to_string())
    }
    fn other(e: impl std::fmt::Display) -> Failure {
        Failure::Other(e.to_string())
    }
}

type Outcome = Result<ExitCode, Failure>;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome = match cli.command {
        Cmd::List => list(),
        Cmd::Validate {
            out,
            fly,
            compare,
            videos,
            only,
            realism_study,
            realism_runs,
            realism_seed,
            sets,
            resume,
        } => {
            let options = qsls::validate::Options {
                compare,
                progress: true,
                videos,
                only,
                realism_runs: realism_study.then_some(realism_runs),
                realism_seed,
                sets,
                resume,
            };
            validate(&out, fly, &options)
        }
        Cmd::Sweep {
            scenario,
            runs,
            varies,
            fly,
            sets,
            seed,
            out,
            shard,
            shard_from_env,
            resume,
        } => {
            let shard = if shard_from_env {
                match qsls::sweep::Shard::from_env() {
                    Ok(s) => Some(s),
                    Err(e) => {
                        eprintln!("error: {e}");
                        return ExitCode::from(2);
                    }
                }
            } else {
                shard
            };
            sweep(
                &scenario, runs, &varies, fly, &sets, seed, out, shard, resume,
            )
        }
        Cmd::SweepMerge { dirs, out } => sweep_merge(&dirs, out),
        Cmd::Plot { dir } => plot(&dir),
        Cmd::Mjcf {
            out,
            scenario,
            sets,
        } => mjcf(&out, &scenario, &sets),
        Cmd::Stability {
            scenario,
            sets,
            fly,
            json,
        } => stability(&scenario, &sets, fly, json),
        Cmd::Run {
            scenario,
            out,
            sets,
            fly,
            log_every,
            animate,
        } => run(&scenario, out, &sets, fly, log_every as usize, animate),
        Cmd::Animate {
            run_dir,
            out,
            fps,
            speed,
            size,
            camera,
            start,
            end,
        } => {
            let out = out.unwrap_or_else(|| run_dir.join("flight.mp4"));
            let mut args = vec![
                "--fps".to_string(),
                fps.to_string(),
                "--speed".into(),
                speed.to_string(),
                "--size".into(),
                size,
                "--camera".into(),
                camera,
            ];
            for (flag, value) in [("--start", start), ("--end", end)] {
                if let Some(v) = value {
                    args.extend([flag.to_string(), v.to_string()]);
                }
            }
            animate(&run_dir, &out, &args)
        }
    };
    match outcome {
        Ok(code) => code,
        Err(Failure::BadInput(e)) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
        Err(Failure::Other(e)) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Write `text` to stdout; a closed pipe (`qsls list | head`) ends the command quietly.
fn say(text: &str) -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => Err(Failure::Other(format!("cannot write to stdout: {e}"))),
    }
}

fn list() -> Outcome {
    for name in scenario::builtin_names() {
        let s = scenario::load(name, &[]).map_err(Failure::other)?;
        say(&format!("{name:24} {}\n", s.description))?;
    }
    Ok(ExitCode::SUCCESS)
}

fn validate(out: &Path, fly: Fly, options: &qsls::validate::Options) -> Outcome {
    stop_on_signals()?;
    let report = match qsls::validate::validate(out, &fly.overrides(), options) {
        Ok(r) => r,
        Err(e @ qsls::validate::ValidateError::Interrupted { .. }) => {
            eprintln!("{e}\ngo on with: {}", resume_command());
            return Ok(ExitCode::from(INTERRUPTED));
        }
        Err(e) => return Err(Failure::other(e)),
    };
    say(&qsls::validate::table(&report))?;
    let realism = qsls::report::realism_tables(&report);
    if !realism.is_empty() {
        say(&format!("\n{realism}"))?;
    }
    say(&format!(
        "report: {} and {}\n",
        out.join("report.md").display(),
        out.join("report.html").display()
    ))?;
    Ok(if report.all_ran() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// Exit code of a command a stop (SIGINT, SIGTERM) ended early, its finished runs kept.
const INTERRUPTED: u8 = 130;

/// On SIGINT, SIGTERM or SIGHUP: start no new run (the runs flying finish and are kept); on a
/// second one, exit at once (the journal already holds every finished run).
fn stop_on_signals() -> Result<(), Failure> {
    ctrlc::set_handler(|| {
        if qsls::batch::stop_requested() {
            eprintln!("\nsecond interrupt: exiting now (the finished runs are kept)");
            std::process::exit(INTERRUPTED as i32);
        }
        eprintln!(
            "\ninterrupt: finishing the runs in flight, starting no new one (again to exit now)"
        );
        qsls::batch::request_stop();
    })
    .map_err(|e| Failure::other(format!("cannot install the signal handler: {e}")))
}

/// The command line that goes on with an interrupted command: this one, with `--resume`.
fn resume_command() -> String {
    let mut args: Vec<String> = std::env::args().collect();
    if !args.iter().any(|a| a == "--resume") {
        args.push("--resume".into());
    }
    args.iter()
        .map(|a| {
            if a.chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_./=,:+".contains(c))
            {
                a.clone()
            } else {
                format!("'{}'", a.replace('\'', "'\\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

#[allow(clippy::too_many_arguments)]
fn sweep(
    which: &str,
    runs: usize,
    varies: &[qsls::sweep::Vary],
    fly: Fly,
    sets: &[String],
    seed: u64,
    out: Option<PathBuf>,
    shard: Option<qsls::sweep::Shard>,
    resume: bool,
) -> Outcome {
    let dir = out.unwrap_or_else(|| PathBuf::from("out").join(format!("sweep-{which}")));
    let overrides = fly.overrides();
    let spec = qsls::sweep::SweepSpec {
        scenario: which,
        runs,
        varies,
        sets,
        overrides: &overrides,
        seed,
    };
    if resume && !qsls::sweep::journal_path(&dir, shard).exists() {
        let identity = spec.identity().map_err(Failure::bad)?;
        if let Some(done) = qsls::sweep::finished_file(&dir, shard, &identity) {
            say(&format!(
                "complete already: {} (nothing to resume)\n",
                done.display()
            ))?;
            return Ok(ExitCode::SUCCESS);
        }
    }
    let journal = spec
        .open_journal(&dir, shard, resume)
        .map_err(Failure::bad)?;
    let kept = journal.found().len();
    if kept > 0 {
        say(&format!(
            "resuming: {kept} runs kept from {}\n",
            journal.path().display()
        ))?;
    }
    stop_on_signals()?;
    let bar = qsls::plot::progress_bar(
        qsls::batch::remaining(spec.indices(shard).len(), Some(&journal)),
        true,
        "{bar:40} {pos}/{len} runs [{elapsed} < {eta}]",
    )
    .map_err(Failure::other)?;
    let on_run = || bar.inc(1);
    let flown = spec.fly(shard, Some(&journal), &on_run);
    bar.finish_and_clear();
    let (identity, timing, runs) = match flown.map_err(Failure::bad)? {
        qsls::sweep::Flown::Complete {
            identity,
            timing,
            runs,
        } => (identity, timing, runs),
        qsls::sweep::Flown::Interrupted { done, total } => {
            eprintln!(
                "interrupted: {done} of {total} runs done, kept in {}\ngo on with: {}",
                journal.path().display(),
                resume_command()
            );
            return Ok(ExitCode::from(INTERRUPTED));
        }
    };
    if let Some(shard) = shard {
        let n = runs.len();
        let path = qsls::sweep::write_shard(
            &dir,
            &qsls::sweep::SweepShard {
                sweep: identity,
                shard,
                timing,
                runs,
            },
        )
        .map_err(Failure::other)?;
        journal.finish().map_err(Failure::other)?;
        say(&format!(
            "shard {} of {}: {n} runs -> {}\n",
            shard.index,
            shard.count,
            path.display()
        ))?;
        return Ok(ExitCode::SUCCESS);
    }
    let s = qsls::sweep::Sweep {
        stats: qsls::sweep::stats(&runs),
        identity,
        timing,
        runs,
    };
    write_sweep(&dir, &s)?;
    journal.finish().map_err(Failure::other)?;
    say(&qsls::sweep::summary_table(&s))?;
    say(&format!(
        "-> {0}/sweep.json, {0}/histogram.png\n",
        dir.display()
    ))?;
    Ok(ExitCode::SUCCESS)
}

/// `dir/sweep.json` and `dir/histogram.png`.
fn write_sweep(dir: &std::path::Path, s: &qsls::sweep::Sweep) -> Result<(), Failure> {
    qsls::sweep::write(dir, s)
        .map_err(|e| e.to_string())
        .and_then(|()| qsls::plot::sweep_histogram(dir, s))
        .map_err(|e| Failure::Other(format!("cannot write {}: {e}", dir.display())))
}

fn sweep_merge(dirs: &[PathBuf], out: Option<PathBuf>) -> Outcome {
    let s = qsls::sweep::merge(dirs).map_err(Failure::bad)?;
    let dir = out.unwrap_or_else(|| dirs[0].clone());
    write_sweep(&dir, &s)?;
    say(&qsls::sweep::summary_table(&s))?;
    say(&format!(
        "merged {} runs -> {1}/sweep.json, {1}/histogram.png\n",
        s.runs.len(),
        dir.display()
    ))?;
    Ok(ExitCode::SUCCESS)
}

/// What `qsls plot` reads of a run's `summary.json` (the rest, such as the `null` error of a
/// run that diverged before its window, it leaves alone).
#[derive(serde::Deserialize)]
struct PlotLabels {
    scenario: String,
    window_s: [f64; 2],
}

fn plot(dir: &Path) -> Outcome {
    // summary.json is optional: without it the whole run is the window
    let summary: Option<PlotLabels> = match std::fs::read_to_string(dir.join("summary.json")) {
        Err(_) => None,
        Ok(text) => Some(serde_json::from_str(&text).map_err(|e| {
            Failure::BadInput(format!("{}: {e}", dir.join("summary.json").display()))
        })?),
    };
    let window = summary
        .as_ref()
        .map_or([0.0, f64::INFINITY], |s| s.window_s);
    let title = summary
        .as_ref()
        .map_or_else(|| dir.display().to_string(), |s| s.scenario.clone());
    let files = qsls::plot::Table::read_csv(&dir.join("timeseries.csv"))
        .and_then(|t| qsls::plot::plot_run(&t, window, &title, dir, None))
        .map_err(Failure::bad)?;
    for f in files {
        say(&format!("wrote {}\n", f.display()))?;
    }
    Ok(ExitCode::SUCCESS)
}

fn mjcf(out: &Path, which: &str, sets: &[String]) -> Outcome {
    let s = scenario::load(which, sets).map_err(Failure::bad)?;
    let v = s.plant.vehicle();
    let write = || -> std::io::Result<()> {
        std::fs::create_dir_all(out)?;
        std::fs::write(
            out.join(mujoco_plant::mjcf::MODEL_FILE),
            mujoco_plant::mjcf::model_xml(&v, s.plant_dt_s),
        )?;
        std::fs::write(out.join("scene.xml"), mujoco_plant::mjcf::scene_xml())
    };
    write().map_err(|e| Failure::Other(format!("cannot write to {}: {e}", out.display())))?;
    say(&format!(
        "wrote {0}/qsls.xml and {0}/scene.xml (view: python -m mujoco.viewer --mjcf {0}/scene.xml)\n",
        out.display()
    ))?;
    Ok(ExitCode::SUCCESS)
}

fn stability(which: &str, sets: &[String], fly: Fly, json: bool) -> Outcome {
    let s = scenario::load_with(which, sets, &fly.overrides()).map_err(Failure::bad)?;
    let report = qsls::stability::analyse(&s).map_err(Failure::bad)?;
    if json {
        let text =
            serde_json::to_string_pretty(&report).map_err(|e| Failure::Other(e.to_string()))?;
        say(&(text + "\n"))?;
    } else {
        say(&report.text())?;
    }
    Ok(if report.spectral_radius < 1.0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

fn run(
    which: &str,
    out: Option<PathBuf>,
    sets: &[String],
    fly: Fly,
    log_every: usize,
    animate_it: bool,
) -> Outcome {
    let s = scenario::load_with(which, sets, &fly.overrides()).map_err(Failure::bad)?;
    let run = s.run().map_err(Failure::bad)?;
    let dir = out.unwrap_or_else(|| PathBuf::from("out").join(&s.name));
    let written = qsls::output::write_run(&dir, &run, log_every)
        .and_then(|()| qsls::output::write_scenario(&dir, &s));
    written.map_err(|e| Failure::Other(format!("cannot write to {}: {e}", dir.display())))?;
    let m = &run.summary;
    say(&format!(
        "{}: plant {} controller {}: mean load error {:.3} mm (rms {:.3}, max {:.3}), mean quad error {:.3} mm, min tension {:.3} N, max cable angle {:.1} deg, max P {:.4}, {}, {} steps in {:.2} s -> {}\n",
        m.scenario,
        m.plant,
        m.controller,
        m.mean_load_error_m * 1e3,
        m.rms_load_error_m * 1e3,
        m.max_load_error_m * 1e3,
        m.mean_quad_error_m * 1e3,
        m.min_tension_n,
        m.max_cable_angle_deg,
        m.max_feasibility_p,
        match m.diverged_at_s {
            Some(t) => format!(
                "DIVERGED at {t:.3} s ({})",
                m.divergence_reason.as_deref().unwrap_or("")
            ),
            None => "no divergence".to_string(),
        },
        m.steps,
        m.wall_time_s,
        dir.display()
    ))?;
    if animate_it {
        let code = animate(&dir, &dir.join("flight.mp4"), &[])?;
        if code != ExitCode::SUCCESS {
            return Ok(code);
        }
    }
    Ok(if m.diverged {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}

/// `python -m qsls.animate RUN_DIR --out OUT ARGS...`: its exit code (2: bad input or no GL
/// context, which it names).
fn animate(run_dir: &Path, out: &Path, args: &[String]) -> Outcome {
    let status = qsls::animate::command(run_dir, out, args)
        .status()
        .map_err(|e| Failure::BadInput(qsls::animate::no_python(&e)))?;
    Ok(match status.code() {
        Some(0) => ExitCode::SUCCESS,
        Some(2) => ExitCode::from(2),
        _ => ExitCode::FAILURE,
    })
}
