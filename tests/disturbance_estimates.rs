//! docs/control-law.md §4.3: with the disturbance-aware derivative model the estimates are truthful. Under a
//! constant force on the load (`hover-force`), the loop settles with `Δ̂_L` on the lumped
//! disturbance the force makes (the formulas below (8), computed by the runner from the true
//! masses and cable direction), `n = n_d`, `r = r_d`, and the load on the reference; the
//! disturbance-free model settles with both off.

use qsls::runner::{RunOutput, Sample};
use qsls::scenario;

fn run(name: &str, sets: &[&str]) -> RunOutput {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    scenario::load(name, &sets).unwrap().run().unwrap()
}

fn angle_deg(a: &nalgebra::Vector3<f64>, b: &nalgebra::Vector3<f64>) -> f64 {
    a.normalize()
        .dot(&b.normalize())
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

/// The last sample that stepped the plant (it carries the forces of its step).
fn settled(out: &RunOutput) -> &Sample {
    &out.samples[out.samples.len() - 2]
}

#[test]
fn under_a_constant_force_the_estimate_equals_the_lumped_disturbance_and_n_equals_n_d() {
    let out = run("hover-force", &[]);
    assert!(!out.summary.diverged);
    let s = settled(&out);
    let d = &s.diagnostics;
    let u = d.law.ude().expect("the UDE law's terms");
    let truth = s.delta_l_external;
    let rel = (u.delta_l_hat - truth).norm() / truth.norm();
    // and along the force, against d_L/m_L itself (0.03 N on 0.05 kg)
    let along = u.delta_l_hat.x / (0.03 / 0.05);
    let r = u.r_d + u.e_r;
    let (a_n, a_r) = (angle_deg(&d.n, &d.n_d), angle_deg(&r, &u.r_d));
    eprintln!(
        "Delta_L-hat {:?}, lumped {:?} ({:.3e} relative), x against d_L/m_L {along:.5}; angle(n, n_d) {a_n:.2e} deg, angle(r, r_d) {a_r:.2e} deg, load error {:.2e} m",
        u.delta_l_hat, truth, rel, s.load_error
    );
    assert!(rel < 0.02, "Delta_L-hat {:?} vs {:?}", u.delta_l_hat, truth);
    assert!((along - 1.0).abs() < 0.02, "{along}");
    assert!(a_n < 0.1, "angle(n, n_d) = {a_n} deg");
    assert!(a_r < 0.1, "angle(r, r_d) = {a_r} deg");
    assert!(s.load_error < 1e-6, "load error {} m", s.load_error);
}

#[test]
fn the_disturbance_free_model_settles_with_the_estimate_and_the_cable_off() {
    let out = run("hover-force", &["controller.kind=\"ude-disturbance-free\""]);
    let s = settled(&out);
    let d = &s.diagnostics;
    let delta_l_hat = d.law.delta_l_hat().expect("the UDE law estimates");
    // docs/control-law.md: Δ̂_L ≈ 12.5 x d_L/m_L and 35° between n and n_d
    assert!(delta_l_hat.x / 0.6 > 10.0, "{delta_l_hat:?}");
    assert!(angle_deg(&d.n, &d.n_d) > 30.0);
}

#[test]
fn the_disturbance_aware_model_halves_the_brownian_error() {
    for name in ["sim-lissajous", "sim-line"] {
        let aware = run(name, &[]).summary.mean_load_error_m;
        let free = run(name, &["controller.kind=\"ude-disturbance-free\""])
            .summary
            .mean_load_error_m;
        eprintln!("{name}: disturbance-aware {aware} m, disturbance-free {free} m");
        assert!(aware <= 0.01, "{name}: {aware} m");
        assert!(free / aware > 1.5, "{name}: {free} / {aware}");
    }
}

fn summary(name: &str, sets: &[&str]) -> qsls::runner::Summary {
    run(name, sets).summary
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
        let estimated = summary(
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
    let free_10 = summary(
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
    let free_5 = summary("sim-lissajous-nodist", &slow);
    assert!(!free_5.diverged, "{:?}", free_5.divergence_reason);
    assert!(
        free_5.mean_load_error_m < 0.01,
        "k = 5: {} m",
        free_5.mean_load_error_m
    );
    for (true_m_l, bound) in [("0.075", 0.015), ("0.15", 0.04)] {
        let aware = summary(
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

/// The load UDE's estimate along each strike of `exp-strikes`, integrated over the half second
/// from the strike [m/s], and the run's mean load error [m].
fn strike_areas(sets: &[&str]) -> (Vec<f64>, f64) {
    let out = run("exp-strikes", sets);
    assert!(!out.summary.diverged);
    let strikes = [(5.0, [1.0, 0.0]), (13.0, [0.0, -1.0])];
    let areas = strikes
        .iter()
        .map(|&(ts, [dx, dy])| {
            out.samples
                .windows(2)
                .filter(|w| w[0].t >= ts - 1e-9 && w[0].t < ts + 0.5)
                .map(|w| {
                    let d = w[0].diagnostics.law.ude().unwrap().delta_l_hat;
                    (d.x * dx + d.y * dy) * (w[1].t - w[0].t)
                })
                .sum()
        })
        .collect();
    (areas, out.summary.mean_load_error_m)
}

#[test]
fn a_strike_is_a_jump_of_the_state_and_stays_out_of_the_load_ude() {
    // docs/control-law.md §13.3: the velocity jump the observer takes at a strike (1 m/s on the
    // load) is kept out of the UDEs' inputs; fed in, the load UDE takes it for a disturbance
    // and the law pushes back on an impulse that is over
    let (kept_out, e_out) = strike_areas(&[]);
    let (fed_in, e_in) =
        strike_areas(&["controller.options.velocity_estimate=\"observer-jumps-in-udes\""]);
    for (o, i) in kept_out.iter().zip(&fed_in) {
        assert!(
            *i > 1.0,
            "fed in, the estimate takes the strike's 1 m/s and more: {i}"
        );
        assert!(o < &(0.6 * i), "kept out {o} m/s against fed in {i} m/s");
    }
    assert!(
        e_out < 0.9 * e_in,
        "mean load error {e_out} m against {e_in} m"
    );
}
