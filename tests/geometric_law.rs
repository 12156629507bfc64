//! The geometric baseline (Sreenath, Lee & Kumar, CDC 2013) in closed loop, against what its
//! structure predicts: exact tracking on the nominal model, and a steady error of exactly
//! `Δ(m_Q + m_L) g / k_x` when it is told a wrong load mass (it has no estimator), where the UDE
//! law's error goes to zero. (The UDE law's own limit under a wrong mass is in
//! `disturbance_estimates.rs`.)

use qsls::runner::Summary;
use qsls::scenario;

fn run(name: &str, sets: &[&str]) -> (Summary, Vec<qsls::runner::Sample>) {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let out = scenario::load(name, &sets)
        .expect("scenario loads")
        .run()
        .expect("plant builds");
    (out.summary, out.samples)
}

const GEOMETRIC: &str = "controller.kind=\"geometric\"";

#[test]
fn geometric_tracks_the_nominal_model_exactly_up_to_sampling() {
    for name in ["sim-line-nodist", "sim-lissajous-nodist"] {
        let (s, _) = run(name, &[GEOMETRIC]);
        assert_eq!(s.controller, "geometric");
        assert!(!s.diverged, "{name}: {:?}", s.divergence_reason);
        assert!(s.min_tension_n > 0.0);
        assert!(
            s.mean_load_error_m < 1e-4,
            "{name}: mean load error {} m",
            s.mean_load_error_m
        );
    }
}

#[test]
fn geometric_steady_error_under_a_wrong_load_mass_is_the_mass_error_over_k_x() {
    // True m_L = 0.05 kg, believed 0.03: at equilibrium the thrust must carry the true weight,
    // -A_z = k_x e_z + 0.23 g = 0.26 g, so k_x e_z = (0.05 - 0.03) g: the load sags 0.3773 m
    // below the reference (e3 is down).
    let sets = [
        "disturbance.brownian=false",
        "controller.model.m_l=0.03",
        "duration_s=60",
        "window_s=[50,60]",
    ];
    let (_, samples) = run("hover", &[&sets[..], &[GEOMETRIC]].concat());
    let k_x = controller::GeometricGains::default().k_x;
    let predicted = (0.05 - 0.03) * 9.81 / k_x;
    let end = samples.last().unwrap();
    assert!(
        ((end.p_l - end.p_d)[2] - predicted).abs() < 1e-3 * predicted.abs(),
        "e_z {} m, predicted {predicted} m",
        (end.p_l - end.p_d)[2]
    );
    assert!((end.p_l - end.p_d).xy().norm() < 1e-9);
    // The UDE law, told the same wrong mass, removes the error.
    let (_, ude) = run("hover", &sets);
    assert!(ude.last().unwrap().load_error < 1e-4);
}
