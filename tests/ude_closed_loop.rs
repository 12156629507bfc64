//! The UDEs in closed loop against the lumped disturbance computed from the plant's own
//! equations: `Δ̂_L = G_L * Δ_L` with `Δ_L = v̇_L - F_xd/m_L - g e3` (16).

use controller::TrajectorySpec;
use controller::math::e3;
use controller::{Controller, ModelParams, UdeController, UdeParams};
use nalgebra::Vector3;
use qsls::plant::analytic::{InitialState, PaperPlant};
use qsls::plant::{ExternalForces, Plant};

/// The plant's true load acceleration, eq (4) with the tension of Sec. III.
fn load_acceleration(plant: &PaperPlant, thrust: f64, f: &ExternalForces) -> Vector3<f64> {
    let p = plant.params;
    let s = &plant.state;
    let r = s.attitude * e3();
    let t_l = plant.tension_at(&s.n, &s.omega, thrust, &r, f);
    (s.n * t_l + f.load) / p.m_l + e3() * p.g
}

#[test]
fn load_ude_tracks_the_filtered_lumped_disturbance_of_constant_forces() {
    let params = ModelParams::default();
    let mut plant = PaperPlant::new(params, &InitialState::default(), 1e-3);
    let mut ctl = UdeController::new(UdeParams::default());
    let k_l = ctl.params.gains.k_l;
    let traj = TrajectorySpec::Hover {
        position: [0.0, 0.0, -1.0],
    }
    .build();
    let forces = ExternalForces {
        load: Vector3::new(0.03, -0.02, 0.01),
        quad: Vector3::new(-0.05, 0.0, 0.02),
    };
    let h = 1e-3;
    // z = G_L * Δ_L, integrated from the plant's instantaneous accelerations at both ends of
    // each step (linear in between), with F_xd held as the controller holds it.
    let mut z = Vector3::zeros();
    let mut worst_late = 0.0_f64;
    let mut last = (Vector3::zeros(), Vector3::zeros());
    for i in 0..15_000 {
        let t = i as f64 * h;
        let out = ctl
            .update(t, &plant.measurement(), &traj.sample(t))
            .unwrap();
        let u = *out.diagnostics.law.ude().expect("the UDE law's terms");
        if t > 5.0 {
            worst_late = worst_late.max((u.delta_l_hat - z).norm());
        }
        last = (u.delta_l_hat, z);
        let thrust = out.command.thrust;
        let acc0 = load_acceleration(&plant, thrust, &forces);
        let a0 = u.f_xd / params.m_l + e3() * params.g;
        plant.advance(&out.command, &forces, h);
        let acc1 = load_acceleration(&plant, thrust, &forces);
        let e = (-k_l * h).exp();
        let c = 1.0 - e;
        // ∫₀ʰ k e^{-k(h-s)} (acc0 + (acc1 - acc0) s/h - a0) ds
        z = z * e + acc0 * c + (acc1 - acc0) * (1.0 - c / (k_l * h)) - a0 * c;
    }
    let scale = last.1.norm();
    eprintln!(
        "max |Δ̂_L - G*Δ_L| after 5 s: {worst_late:e} m/s² (|Δ_L| = {scale:.4}, Δ̂_L = {:?})",
        last.0
    );
    assert!(scale > 0.1, "the forces give a lumped term of {scale} m/s²");
    assert!(
        worst_late < 1e-3 * scale,
        "Δ̂_L differs from G*Δ_L by {worst_late:e} (|Δ| = {scale})"
    );
}
