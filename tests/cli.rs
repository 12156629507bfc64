//! The `qsls` binary as a user runs it.

use std::process::Command;

fn qsls(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_qsls"))
        .args(args)
        .output()
        .expect("qsls runs")
}

/// A 2 s hover run into a fresh temporary folder.
fn short_hover(tag: &str) -> (std::path::PathBuf, std::process::Output) {
    short_hover_with(tag, &[])
}

/// The same with further arguments.
fn short_hover_with(tag: &str, more: &[&str]) -> (std::path::PathBuf, std::process::Output) {
    let dir = std::env::temp_dir().join(format!("qsls-{tag}-{}", std::process::id()));
    let mut args = vec![
        "run",
        "hover",
        "--out",
        dir.to_str().unwrap(),
        "--set",
        "duration_s=2",
        "--set",
        "window_s=[1,2]",
    ];
    args.extend_from_slice(more);
    let out = qsls(&args);
    (dir, out)
}

#[test]
fn run_writes_timeseries_and_summary_with_the_documented_fields() {
    let (dir, out) = short_hover("cli");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("mean load error"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    for key in [
        "scenario",
        "plant",
        "controller",
        "duration_s",
        "window_s",
        "mean_load_error_m",
        "rms_load_error_m",
        "max_load_error_m",
        "mean_quad_error_m",
        "min_tension_n",
        "max_cable_angle_deg",
        "max_feasibility_p",
        "diverged",
        "diverged_at_s",
        "steps",
        "wall_time_s",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    assert_eq!(summary["steps"], 2001);
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("t_s,p_d_x_m")
            && header.contains("load_error_m")
            && header.contains("tension_n")
    );
    assert_eq!(
        csv.lines().count(),
        2002,
        "one row per control step plus the header"
    );
}

#[test]
fn bad_input_exits_with_code_2_and_says_why() {
    for (args, needle) in [
        (
            vec!["run", "hover", "--set", "controller.gains.nope=1"],
            "controller.gains.nope",
        ),
        (
            vec!["run", "hover", "--set", "duration_s=abc"],
            "duration_s",
        ),
        (vec!["run", "/no/such/file.json"], "no scenario named"),
        // a step that would never reach the end of the run
        (
            vec!["run", "sim-lissajous", "--set", "plant_dt_s=1e-300"],
            "plant_dt_s: plant timestep 1e-300 s is outside [1e-6, 1e0] s",
        ),
        // a run too long to end: refused by its step count
        (
            vec!["run", "hover", "--set", "duration_s=1e9"],
            "duration_s / plant_dt_s = 1e12 plant steps; at most 1e8",
        ),
        // initial states a flight cannot start from (they used to run, reported diverged at 0 s)
        (
            vec![
                "run",
                "hover",
                "--set",
                "initial.load_position=[1e308,0,-1]",
            ],
            "initial.load_position[0] = 1e308 is outside its admissible range [-10000, 10000] m",
        ),
        (
            vec![
                "run",
                "hover",
                "--set",
                "initial.cable_direction=[0,9.2e18,-1]",
            ],
            "initial.cable_direction[1] = 9.2e18 is outside its admissible range [-1000, 1000]",
        ),
        (
            vec!["run", "hover", "--set", "initial.yaw=-1e308"],
            "initial.yaw = -1e308 is outside its admissible range [-1000, 1000] rad",
        ),
        (
            vec!["run", "hover", "--set", "initial.load_velocity=[0,0,1e3]"],
            "initial.load_velocity[2] = 1000 is outside its admissible range [-100, 100] m/s",
        ),
        (
            vec![
                "run",
                "hover",
                "--set",
                "initial.cable_direction=[0,0,1e-9]",
            ],
            "initial.cable_direction must be a non-zero vector",
        ),
    ] {
        let out = qsls(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn list_names_the_builtin_scenarios() {
    let out = qsls(&["list"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for name in ["hover", "sim-lissajous", "sim-line-nodist"] {
        assert!(text.contains(name), "{text}");
    }
}

#[test]
fn plot_replots_a_saved_run() {
    let (dir, out) = short_hover("plot");
    assert!(out.status.success());
    let out = qsls(&["plot", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for p in ["error", "cable", "estimates", "commands", "path"] {
        assert!(dir.join(format!("{p}.png")).exists());
    }
    let out = qsls(&["plot", "/no/such/run"]);
    assert_eq!(out.status.code(), Some(2));
}

/// A run that diverges before its window has no mean error (`null` in summary.json); it is
/// the run one most wants to look at, and it replots.
#[test]
fn plot_replots_a_run_that_diverged_before_its_window() {
    let (dir, out) = short_hover_with(
        "plot-diverged",
        &[
            "--controller",
            "ude-paper",
            "--set",
            "duration_s=8",
            "--set",
            "window_s=[7,8]",
        ],
    );
    assert!(
        !out.status.success(),
        "ude-paper diverges (exit code not 0)"
    );
    let summary = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    assert!(summary.contains("\"mean_load_error_m\": null"), "{summary}");
    let out = qsls(&["plot", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.join("error.png").exists());
}

#[test]
fn list_into_a_closed_pipe_ends_quietly() {
    // the reader is gone before qsls writes (as with `qsls list | head -0`)
    let mut child = Command::new(env!("CARGO_BIN_EXE_qsls"))
        .arg("list")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "status {:?}: {err}", out.status);
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn absurd_and_negative_parameters_are_refused_with_their_admissible_range() {
    for (set, needle) in [
        (
            "plant.model.ell=1e9",
            "plant.model: ell = 1e9 is outside its admissible range (0, 100] m",
        ),
        (
            "controller.model.m_l=-1",
            "controller.model: m_l = -1 is outside its admissible range (0, 1000] kg",
        ),
        (
            "controller.gains.k_l=1e9",
            "controller.gains: gain k_l = 1e9 is outside its admissible range [0, 10000] 1/s",
        ),
    ] {
        let out = qsls(&["run", "hover", "--set", set]);
        assert_eq!(out.status.code(), Some(2), "{set}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{set}: {err}");
    }
}

#[test]
fn log_every_10_writes_every_tenth_row_and_the_same_summary() {
    let run = |tag: &str, every: &str| {
        let (dir, out) = short_hover_with(&format!("every-{tag}"), &["--log-every", every]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let mut summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap())
                .unwrap();
        summary.as_object_mut().unwrap().remove("wall_time_s");
        let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
        let rows: Vec<String> = csv.lines().skip(1).map(str::to_string).collect();
        (summary, rows)
    };
    let (all, every_row) = run("1", "1");
    let (tenth, rows) = run("10", "10");
    assert_eq!(all, tenth, "the summary is over every step");
    assert_eq!(every_row.len(), 2001);
    assert_eq!(rows.len(), 201);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row, &every_row[10 * k], "row {k} is step {}", 10 * k);
    }
    assert_eq!(
        qsls(&["run", "hover", "--log-every", "0"]).status.code(),
        Some(2)
    );
}

#[test]
fn stability_exits_0_when_stable_1_when_not_and_2_on_a_law_it_cannot_linearise() {
    let base = [
        "stability",
        "hover",
        "--plant",
        "rigid",
        "--set",
        "control_period_s=0.01",
    ];
    let out = qsls(&base);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}");
    assert!(
        text.contains("(stable)") && text.contains("k_l = 10 (10.0000 in use"),
        "{text}"
    );
    // the paper's gains with the measured attitude (docs/control-law.md §8)
    let mut fixed = base.to_vec();
    fixed.extend([
        "--set",
        "controller.options.gain_schedule=fixed",
        "--set",
        "controller.options.attitude_prediction=off",
    ]);
    let out = qsls(&fixed);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{text}");
    assert!(text.contains("UNSTABLE"), "{text}");
    let mut json = base.to_vec();
    json.push("--json");
    let out = qsls(&json);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert!(v["spectral_radius"].as_f64().unwrap() < 1.0);
    let mut geometric = base.to_vec();
    geometric.extend(["--controller", "geometric"]);
    let out = qsls(&geometric);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("'geometric'"));
}
