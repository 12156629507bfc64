//! Scenarios as data: every built-in parses, overrides work, and bad input is a clear error.

use controller::TrajectorySpec;
use qsls::scenario::{self, ScenarioError};

fn sets(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

#[test]
fn every_builtin_scenario_parses_and_validates() {
    let names = scenario::builtin_names();
    for required in [
        "hover",
        "sim-lissajous",
        "sim-lissajous-nodist",
        "sim-line",
        "sim-line-nodist",
    ] {
        assert!(names.contains(&required), "missing built-in {required}");
    }
    for name in names {
        let s = scenario::load(name, &[]).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.name, name, "file name and scenario name differ");
    }
}

#[test]
fn dotted_overrides_reach_nested_fields() {
    let s = scenario::load(
        "sim-lissajous",
        &sets(&[
            "controller.gains.k_l=5",
            "disturbance.seed=7",
            "trajectory.v_d=0.75",
            "plant.model.m_l=0.08",
        ]),
    )
    .unwrap();
    assert_eq!(s.controller.gains.k_l, 5.0);
    assert_eq!(s.disturbance.seed, 7);
    assert_eq!(s.plant.model.m_l, 0.08);
    assert_eq!(
        s.controller.model.m_l, 0.05,
        "the controller's belief is separate from the plant's truth"
    );
    assert!(matches!(s.trajectory, TrajectorySpec::Lissajous { v_d, .. } if v_d == 0.75));
}

#[test]
fn unknown_key_is_an_error_that_names_it() {
    let e = scenario::load("sim-lissajous", &sets(&["controller.gains.k_z=5"])).unwrap_err();
    // the error says which scenario, and is the unknown key inside it
    let ScenarioError::In { origin, source } = &e else {
        panic!("{e:?}")
    };
    assert_eq!(origin, "built-in scenario 'sim-lissajous'");
    assert!(
        matches!(**source, ScenarioError::UnknownKey { ref key, .. } if key == "controller.gains.k_z")
    );
    let e = e.to_string();
    assert!(
        e.contains("controller.gains.k_z") && e.contains("k_l"),
        "{e}"
    );
}

#[test]
fn bad_value_is_an_error_that_names_the_field() {
    let e = scenario::load("sim-lissajous", &sets(&["controller.gains.k_l=fast"]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("controller.gains.k_l"), "{e}");
    let e = scenario::load("sim-lissajous", &sets(&["plant.model.m_l=-1"]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("m_l"), "{e}");
    let e = scenario::load("sim-lissajous", &sets(&["control_period_s=0.0015"]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("plant_dt_s"), "{e}");
}

#[test]
fn bad_file_is_an_error_that_names_the_problem() {
    let dir = std::env::temp_dir().join(format!("qsls-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.json");
    std::fs::write(&path, r#"{"name": "x", "duration_s": 1, "window_s": [0, 1], "trajectory": {"kind": "hover", "position": [0, 0]}}"#).unwrap();
    let e = scenario::load(path.to_str().unwrap(), &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("trajectory"), "{e}");
    std::fs::write(&path, "{ not json").unwrap();
    assert!(scenario::load(path.to_str().unwrap(), &[]).is_err());
    let e = scenario::load("no-such-scenario", &[]).unwrap_err();
    assert!(matches!(e, ScenarioError::NotFound { .. }), "{e:?}");
    let e = e.to_string();
    assert!(e.contains("sim-lissajous"), "lists the built-ins: {e}");
}
