//! The geometric baseline (Sreenath, Lee & Kumar, CDC 2013) in closed loop, against what its
//! structure predicts: exact tracking on the nominal model, and a steady error of exactly
//! `Δ(m_Q + m_L) g / k_x` when it is told a wrong load mass (it has no estimator), where the UDE
//! law's error goes to zero; and the UDE law's own limit under a wrong mass.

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

/// An uncertain load mass (docs/control-law.md §4.3), the law flying with the told mass
/// (`options.load_mass = told`): told 0.03 kg, the law with the disturbance-free derivative
/// model at the paper's bandwidth (`k_L = k_C = 10`) diverges on the disturbance-free Lissajous
/// with a true 0.075 kg and flies at half the bandwidth; the disturbance-aware model flies at the
/// paper's bandwidth up to a load five times heavier than believed. With the load mass estimated
/// (the default, §10) the default law flies both loads to under 1 mm.
#[test]
fn the_disturbance_aware_model_tolerates_a_load_five_times_heavier_than_believed() {
    let told = "controller.model.m_l=0.03";
    let free = "controller.kind=\"ude-disturbance-free\"";
    for (true_m_l, bound) in [("0.075", 1e-3), ("0.15", 1e-3)] {
        let (estimated, _) = run(
            "sim-lissajous-nodist",
            &[told, &format!("plant.model.m_l={true_m_l}")],
        );
        assert!(
            !estimated.diverged && estimated.mean_load_error_m < bound,
            "with the mass estimated, true {true_m_l} kg: {:?} {} m",
            estimated.divergence_reason,
            estimated.mean_load_error_m
        );
    }
    let fixed_mass = "controller.options.load_mass=\"told\"";
    let (free_10, _) = run(
        "sim-lissajous-nodist",
        &[told, fixed_mass, free, "plant.model.m_l=0.075"],
    );
    assert!(
        free_10.diverged,
        "k = 10 flew: {} m",
        free_10.mean_load_error_m
    );
    let slow = [
        told,
        fixed_mass,
        free,
        "plant.model.m_l=0.075",
        "controller.gains.k_l=5",
        "controller.gains.k_c=5",
    ];
    let (free_5, _) = run("sim-lissajous-nodist", &slow);
    assert!(!free_5.diverged, "{:?}", free_5.divergence_reason);
    assert!(
        free_5.mean_load_error_m < 0.01,
        "k = 5: {} m",
        free_5.mean_load_error_m
    );
    for (true_m_l, bound) in [("0.075", 0.015), ("0.15", 0.04)] {
        let (aware, _) = run(
            "sim-lissajous-nodist",
            &[told, fixed_mass, &format!("plant.model.m_l={true_m_l}")],
        );
        assert!(
            !aware.diverged,
            "true {true_m_l} kg: {:?}",
            aware.divergence_reason
        );
        assert!(
            aware.mean_load_error_m < bound,
            "true {true_m_l} kg: {} m",
            aware.mean_load_error_m
        );
    }
}
