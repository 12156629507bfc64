//! The default law's robustness matrix, on the rigid plant (the same physics as MuJoCo's, written
//! independently; `qsls validate` and docs/control-law.md §11 have the MuJoCo one): four
//! scenarios, with and without the motion-capture loop, the controller at 50, 100, 200 and
//! 1000 Hz, and at 100 Hz with true states and a motor lag of 10, 20 and 50 ms. The law flies
//! every one; with the paper's fixed gains it does not (the same matrix loses 100 Hz hover
//! with true states, docs/control-law.md §8).

use qsls::scenario::{self, Overrides, PlantKind};

const SCENARIOS: [&str; 4] = [
    "hover",
    "exp-lissajous-0.5",
    "exp-lissajous-1.0",
    "exp-wind",
];

/// Every case of the matrix as `--set`s.
fn cases() -> Vec<Vec<String>> {
    let mut cases = Vec::new();
    for motion_capture in [true, false] {
        for period in [0.02, 0.01, 0.005, 0.001] {
            cases.push(vec![
                format!("sensing.motion_capture={motion_capture}"),
                format!("control_period_s={period}"),
            ]);
        }
    }
    for lag in [0.01, 0.02, 0.05] {
        cases.push(vec![
            "sensing.motion_capture=false".to_string(),
            "control_period_s=0.01".to_string(),
            format!("plant.airframe.motor_time_constant={lag}"),
        ]);
    }
    cases
}

/// `(scenario, sets, diverged, mean load error [m])` for every run of the matrix, two at a time.
fn fly(extra: &[&str]) -> Vec<(String, Vec<String>, bool, f64)> {
    let mut jobs = Vec::new();
    for name in SCENARIOS {
        for mut sets in cases() {
            sets.extend(extra.iter().map(|s| s.to_string()));
            jobs.push((name.to_string(), sets));
        }
    }
    let results = std::sync::Mutex::new(Vec::new());
    let next = std::sync::atomic::AtomicUsize::new(0);
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                    let Some((name, sets)) = jobs.get(i) else {
                        break;
                    };
                    let sc = scenario::load_with(
                        name,
                        sets,
                        &Overrides {
                            plant: Some(PlantKind::Rigid),
                            controller: None,
                            ..Default::default()
                        },
                    )
                    .unwrap();
                    let out = sc.run().unwrap();
                    results.lock().unwrap().push((
                        name.clone(),
                        sets.clone(),
                        out.summary.diverged,
                        out.summary.mean_load_error_m,
                    ));
                }
            });
        }
    });
    results.into_inner().unwrap()
}

/// Flies: no divergence, and a mean load error under 10 cm (the slowest case, `exp-wind` with
/// 50 ms motors, where the schedule takes the inner gains to 0.31 of the paper's, is at 6.5 cm).
#[test]
fn the_default_law_flies_every_case_of_the_robustness_matrix() {
    let runs = fly(&[]);
    assert_eq!(runs.len(), SCENARIOS.len() * cases().len());
    let failed: Vec<String> = runs
        .iter()
        .filter(|(_, _, diverged, err)| *diverged || !(*err < 0.1))
        .map(|(name, sets, _, err)| format!("{name} {sets:?}: {err} m"))
        .collect();
    assert!(
        failed.is_empty(),
        "{} of {} failed: {failed:#?}",
        failed.len(),
        runs.len()
    );
}

#[test]
fn the_papers_fixed_gains_lose_hover_at_100_hz_with_true_states() {
    let sc = scenario::load_with(
        "hover",
        &[
            "sensing.motion_capture=false".into(),
            "control_period_s=0.01".into(),
            "controller.options.gain_schedule=\"fixed\"".into(),
            "controller.options.attitude_prediction=\"off\"".into(),
        ],
        &Overrides {
            plant: Some(PlantKind::Rigid),
            controller: None,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(sc.run().unwrap().summary.diverged);
}
