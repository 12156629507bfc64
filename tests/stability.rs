//! `qsls stability`: the linearisation of the sampled closed loop, checked against a system whose
//! eigenvalues are known, and against what the simulations of the same loops do.

use qsls::scenario;
use qsls::stability::{
    ClosedLoopMap, analyse, dominant_eigenvalue, eigenvector_magnitudes, jacobian, spectral_radius,
};

/// A damped rotation in the plane, `x → ρ R(φ) x`, beside a decaying third state, through a
/// nonlinear change of coordinates: the eigenvalues of its Jacobian at 0 are `ρ e^{±iφ}` and
/// `0.5`, whatever the coordinates.
fn known_map(x: &[f64]) -> Result<Vec<f64>, String> {
    let (rho, phi) = (0.97_f64, 0.3_f64);
    // u = x + 0.1 x², an invertible change of coordinates near 0
    let to_u = |v: f64| v + 0.1 * v * v;
    let from_u = |u: f64| (-1.0 + (1.0 + 0.4 * u).sqrt()) / 0.2;
    let u: Vec<f64> = x.iter().map(|&v| to_u(v)).collect();
    let next = [
        rho * (phi.cos() * u[0] - phi.sin() * u[1]),
        rho * (phi.sin() * u[0] + phi.cos() * u[1]),
        0.5 * u[2] + 0.2 * u[0],
    ];
    Ok(next.iter().map(|&u| from_u(u)).collect())
}

#[test]
fn central_differences_recover_the_known_eigenvalues_of_a_nonlinear_map() {
    let j = jacobian(known_map, &[0.0, 0.0, 0.0], 1e-6).unwrap();
    let l = dominant_eigenvalue(&j).unwrap();
    assert!((l.magnitude() - 0.97).abs() < 1e-8, "{l:?}");
    assert!((l.im.atan2(l.re) - 0.3).abs() < 1e-8, "{l:?}");
    // the dominant mode lives in the rotating plane: the decaying state is only driven by it
    let v = eigenvector_magnitudes(&j, l);
    assert!(
        (v[0] - 1.0).abs() < 1e-6 || (v[1] - 1.0).abs() < 1e-6,
        "{v:?}"
    );
    assert!(
        (v[0] - v[1]).abs() < 1e-6,
        "a rotation moves both equally: {v:?}"
    );
}

fn hover(sets: &[&str]) -> scenario::Scenario {
    let mut all = vec!["disturbance.brownian=false".to_string()];
    all.extend(sets.iter().map(|s| s.to_string()));
    scenario::load_with(
        "hover",
        &all,
        &scenario::Overrides {
            plant: Some(scenario::PlantKind::Rigid),
            controller: None,
            ..Default::default()
        },
    )
    .unwrap()
}

#[test]
fn the_hover_found_is_a_fixed_point_of_the_simulated_loop() {
    // a tether offset and a wrong load mass move the hover away from the ideal one
    // (with the attitude prediction on, the search does not find this hover: Newton's method
    // leaves it, residual 1e24, though the simulation flies it to 0.003 mm; docs/control-law.md
    // §12, open)
    let s = hover(&[
        "control_period_s=0.01",
        "plant.airframe.tether_offset=[0.02,0,0.03]",
        "controller.model.m_l=0.03",
        "controller.options.attitude_prediction=off",
    ]);
    let map = ClosedLoopMap::new(&s).unwrap();
    let (x, residual) = map.fixed_point().unwrap();
    assert!(residual < 1e-10, "residual {residual:e}");
    assert_eq!(x.len(), map.len());
    assert_eq!(map.labels().len(), map.len());
}

/// The verdict of the linearisation against the simulation of the same loop (rigid plant, true
/// states, no disturbance): a loop the linearisation calls unstable leaves the hover it was
/// nudged from, one it calls stable returns to it.
fn simulated_error_after(s: &scenario::Scenario, seconds: f64) -> (bool, f64) {
    let mut s = s.clone();
    s.duration_s = seconds;
    s.window_s = [seconds - 5.0, seconds];
    // start the load 1 cm off the hover
    s.initial.load_position = [0.01, 0.0, -1.0];
    let out = s.run().unwrap();
    (out.summary.diverged, out.summary.mean_load_error_m)
}

#[test]
fn fixed_gains_at_100_hz_are_unstable_and_the_simulation_diverges() {
    // (the law with the measured attitude: §8's finding)
    let s = hover(&[
        "control_period_s=0.01",
        "controller.options.gain_schedule=fixed",
        "controller.options.attitude_prediction=off",
    ]);
    let rho = spectral_radius(&s).unwrap();
    assert!(rho > 1.0, "spectral radius {rho}");
    let (diverged, _) = simulated_error_after(&s, 120.0);
    assert!(
        diverged,
        "the linearisation says unstable ({rho}); the run did not diverge"
    );
}

#[test]
fn fixed_gains_at_200_hz_are_stable_and_the_simulation_settles() {
    let s = hover(&[
        "control_period_s=0.005",
        "controller.options.gain_schedule=fixed",
    ]);
    let rho = spectral_radius(&s).unwrap();
    assert!(rho < 1.0, "spectral radius {rho}");
    let (diverged, err) = simulated_error_after(&s, 30.0);
    assert!(
        !diverged && err < 1e-4,
        "stable ({rho}) but the error is {err} m"
    );
}

#[test]
fn the_default_schedule_at_100_hz_is_stable_with_a_gain_margin_of_two_on_every_ude() {
    let s = hover(&["control_period_s=0.01"]);
    let r = analyse(&s).unwrap();
    assert!(r.spectral_radius < 1.0, "{}", r.text());
    for m in &r.margins {
        // None: no factor up to the search's end reaches 1
        assert!(m.factor.is_none_or(|f| f >= 2.0), "{}", r.text());
    }
    let (diverged, err) = simulated_error_after(&s, 30.0);
    assert!(!diverged && err < 1e-4, "error {err} m");
}

#[test]
fn stability_refuses_a_law_it_cannot_linearise_by_name() {
    let mut s = hover(&[]);
    s.controller.kind = controller::LawKind::Geometric;
    let e = ClosedLoopMap::new(&s).unwrap_err();
    assert!(e.contains("geometric"), "{e}");
}
