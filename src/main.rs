//! `qsls`: run the paper's scenarios from the command line.

use clap::{Parser, Subcommand};
use qsls::scenario::{self, ControllerKind, PlantKind};
use std::path::PathBuf;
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

#[derive(Subcommand)]
enum Cmd {
    /// List the built-in scenarios.
    List,
    /// Run the paper's sim-* and exp-* scenarios, check them against the paper, cross-check the
    /// MuJoCo runs on the rigid plant, plot them, and write DIR/report.md. Exit code 0 only if
    /// every scenario ran without divergence.
    Validate {
        #[arg(long, default_value = "out/validation")]
        out: PathBuf,
        /// Fly every scenario on this plant instead of its own.
        #[arg(long)]
        plant: Option<PlantKind>,
        /// Fly every scenario with this controller instead of its own.
        #[arg(long)]
        controller: Option<ControllerKind>,
        /// Also fly every scenario with each baseline controller, and add a column for each.
        #[arg(long)]
        compare: bool,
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
        #[arg(long)]
        controller: Option<ControllerKind>,
        #[arg(long)]
        plant: Option<PlantKind>,
        /// Fixed overrides applied to every run.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Seed of the sweep (each run's seed derives from it).
        #[arg(long, default_value_t = 1)]
        seed: u64,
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
        /// Which plant flies it (overrides `plant.kind`).
        #[arg(long)]
        plant: Option<PlantKind>,
        /// Which controller flies it (overrides `controller.kind`): ude, nominal, ude-paper.
        #[arg(long)]
        controller: Option<ControllerKind>,
    },
}

/// Exit code for bad input (a bad scenario, key or value).
const BAD_INPUT: u8 = 2;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Cmd::List => {
            for name in scenario::builtin_names() {
                let s = scenario::load(name, &[]).expect("built-in scenarios parse (tested)");
                println!("{name:24} {}", s.description);
            }
            ExitCode::SUCCESS
        }
        Cmd::Validate {
            out,
            plant,
            controller,
            compare,
        } => match qsls::validate::validate(&out, plant, controller, compare, true) {
            Ok(report) => {
                print!("{}", qsls::validate::table(&report));
                println!("report: {}", out.join("report.md").display());
                if report.all_ran() {
                    ExitCode::SUCCESS
                } else {
                    ExitCode::FAILURE
                }
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
        Cmd::Sweep {
            scenario: which,
            runs,
            varies,
            controller,
            plant,
            mut sets,
            seed,
            out,
        } => {
            if let Some(p) = plant {
                sets.push(format!("plant.kind=\"{}\"", p.name()));
            }
            if let Some(c) = controller {
                sets.push(format!("controller.kind=\"{}\"", c.name()));
            }
            match qsls::sweep::sweep(&which, runs, &varies, &sets, seed, true) {
                Ok(s) => {
                    let dir =
                        out.unwrap_or_else(|| PathBuf::from("out").join(format!("sweep-{which}")));
                    if let Err(e) = qsls::sweep::write(&dir, &s) {
                        eprintln!("error: cannot write {}: {e}", dir.display());
                        return ExitCode::FAILURE;
                    }
                    print!("{}", qsls::sweep::summary_table(&s));
                    println!(
                        "-> {}/sweep.json, {}/histogram.png",
                        dir.display(),
                        dir.display()
                    );
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(BAD_INPUT)
                }
            }
        }
        Cmd::Plot { dir } => {
            let summary: Option<serde_json::Value> =
                std::fs::read_to_string(dir.join("summary.json"))
                    .ok()
                    .and_then(|t| serde_json::from_str(&t).ok());
            let window = summary
                .as_ref()
                .and_then(|s| Some([s["window_s"][0].as_f64()?, s["window_s"][1].as_f64()?]))
                .unwrap_or([0.0, f64::INFINITY]);
            let title = summary
                .as_ref()
                .and_then(|s| s["scenario"].as_str().map(str::to_string))
                .unwrap_or_else(|| dir.display().to_string());
            let result = qsls::plot::Table::read_csv(&dir.join("timeseries.csv"))
                .and_then(|t| qsls::plot::plot_run(&t, window, &title, &dir, None));
            match result {
                Ok(files) => {
                    for f in files {
                        println!("wrote {}", f.display());
                    }
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(BAD_INPUT)
                }
            }
        }
        Cmd::Mjcf {
            out,
            scenario: which,
            sets,
        } => {
            let s = match scenario::load(&which, &sets) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(BAD_INPUT);
                }
            };
            let v = s.plant.vehicle();
            let write = || -> std::io::Result<()> {
                std::fs::create_dir_all(&out)?;
                std::fs::write(
                    out.join(mujoco_plant::mjcf::MODEL_FILE),
                    mujoco_plant::mjcf::model_xml(&v, s.plant_dt_s),
                )?;
                std::fs::write(out.join("scene.xml"), mujoco_plant::mjcf::scene_xml())
            };
            match write() {
                Ok(()) => {
                    println!(
                        "wrote {0}/qsls.xml and {0}/scene.xml (view: python -m mujoco.viewer --mjcf {0}/scene.xml)",
                        out.display()
                    );
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: cannot write to {}: {e}", out.display());
                    ExitCode::FAILURE
                }
            }
        }
        Cmd::Run {
            scenario: which,
            out,
            mut sets,
            plant,
            controller,
        } => {
            if let Some(p) = plant {
                sets.push(format!("plant.kind=\"{}\"", p.name()));
            }
            if let Some(c) = controller {
                sets.push(format!("controller.kind=\"{}\"", c.name()));
            }
            let s = match scenario::load(&which, &sets) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(BAD_INPUT);
                }
            };
            let run = match s.run() {
                Ok(run) => run,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(BAD_INPUT);
                }
            };
            let dir = out.unwrap_or_else(|| PathBuf::from("out").join(&s.name));
            if let Err(e) = qsls::output::write_run(&dir, &run) {
                eprintln!("error: cannot write to {}: {e}", dir.display());
                return ExitCode::FAILURE;
            }
            let m = &run.summary;
            println!(
                "{}: plant {} controller {}: mean load error {:.3} mm (rms {:.3}, max {:.3}), mean quad error {:.3} mm, min tension {:.3} N, max cable angle {:.1} deg, max P {:.4}, {}, {} steps in {:.2} s -> {}",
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
            );
            if m.diverged {
                ExitCode::FAILURE
            } else {
                ExitCode::SUCCESS
            }
        }
    }
}
