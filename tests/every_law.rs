//! Every law of [`LawKind::ALL`] flies through the CLI and is offered by its help: a new law
//! cannot be half-added. (The FMU side is `fmu/tests/c_abi.rs`, by enumeration value; the
//! `validate --compare` side is `tests/validation.rs`.)

use controller::{Choice, LawKind};
use std::process::Command;

fn qsls(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_qsls"))
        .args(args)
        .output()
        .expect("qsls runs")
}

#[test]
fn every_law_flies_sim_lissajous_nodist_through_the_cli() {
    for &kind in LawKind::ALL {
        let dir =
            std::env::temp_dir().join(format!("qsls-law-{}-{}", kind.name(), std::process::id()));
        let out = qsls(&[
            "run",
            "sim-lissajous-nodist",
            "--controller",
            kind.name(),
            "--out",
            dir.to_str().unwrap(),
        ]);
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(summary["controller"], kind.name());
        // the paper's printed derivatives diverge (docs/control-law.md); every other law flies
        let diverges = kind == LawKind::UdePaper;
        assert_eq!(
            out.status.success(),
            !diverges,
            "{kind}: {}",
            String::from_utf8_lossy(&out.stdout)
        );
        assert_eq!(summary["diverged"], diverges, "{kind}");
        if !diverges {
            let e = summary["mean_load_error_m"].as_f64().unwrap();
            assert!(e < 0.01, "{kind}: mean load error {e} m");
        }
        // the CSV labels what this law computes
        let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
        let header = csv.lines().next().unwrap();
        let estimates = header.contains("delta_l_hat_x_m_s2");
        assert_eq!(estimates, kind != LawKind::Geometric, "{kind}: {header}");
        assert_eq!(
            header.contains("load_force_a_x_n"),
            kind == LawKind::Geometric,
            "{kind}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn run_help_lists_every_law_and_plant_with_its_help() {
    let out = qsls(&["run", "--help"]);
    let help = String::from_utf8_lossy(&out.stdout);
    for &kind in LawKind::ALL {
        assert!(help.contains(kind.name()), "--help lacks {kind}:\n{help}");
        assert!(
            help.contains(kind.help()),
            "--help lacks the help of {kind}:\n{help}"
        );
    }
    for plant in ["analytic", "mujoco", "rigid"] {
        assert!(help.contains(plant), "{help}");
    }
    let out = qsls(&["run", "hover", "--controller", "pid"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("ude-numdiff"));
}
