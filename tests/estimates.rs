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
