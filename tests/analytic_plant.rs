//! The paper-fidelity plant against conservation laws and small-oscillation theory.

use controller::TrajectorySpec;
use controller::math::e3;
use controller::{Command, Controller, Measurement, ModelParams, UdeController, UdeParams};
use nalgebra::{Matrix3, Vector3};
use qsls::disturbance::{DisturbanceConfig, Disturbances};
use qsls::plant::analytic::{InitialState, PaperPlant};
use qsls::plant::{ExternalForces, Plant};

/// Hover thrust for the whole system, body rates zero.
fn hover_command(p: &ModelParams) -> Command {
    Command {
        thrust: (p.m_q + p.m_l) * p.g,
        body_rates: Vector3::zeros(),
    }
}

fn swing_start(angle_rad: f64) -> InitialState {
    InitialState {
        load_position: Vector3::zeros(),
        cable_direction: Vector3::new(angle_rad.sin(), 0.0, -angle_rad.cos()),
        ..InitialState::default()
    }
}

#[test]
fn cable_length_and_attitude_do_not_drift_over_60_s_of_closed_loop_flight() {
    let params = ModelParams::default();
    let mut plant = PaperPlant::new(params, &InitialState::default(), 1e-3);
    let mut ctl = UdeController::new(UdeParams::default());
    let traj = TrajectorySpec::Lissajous {
        v_d: 1.0,
        offset: [0.0; 3],
    }
    .build();
    let mut dist = Disturbances::new(&DisturbanceConfig::default());
    let dt = 1e-3;
    let (mut worst_len, mut worst_orth) = (0.0_f64, 0.0_f64);
    for i in 0..60_000 {
        let t = i as f64 * dt;
        let m = plant.measurement();
        let cmd = ctl
            .update(t, &m, &traj.sample(t))
            .expect("controller runs")
            .command;
        plant.advance(&cmd, &dist.forces(t, dt), dt);
        let m: Measurement = plant.measurement();
        worst_len = worst_len.max(((m.quad_position - m.load_position).norm() - params.ell).abs());
        let r = m.attitude;
        worst_orth = worst_orth.max((r.transpose() * r - Matrix3::identity()).abs().max());
    }
    eprintln!("worst cable length error {worst_len:e} m, worst max|RᵀR - I| {worst_orth:e}");
    assert!(worst_len < 1e-9, "cable length drifted by {worst_len:e} m");
    assert!(worst_orth < 1e-12, "R left SO(3) by {worst_orth:e}");
}

/// With `R = I` and constant thrust `T`, the thrust does work `-T Δ(e3ᵀp_Q)`, so
/// `E + T e3ᵀp_Q` is conserved (no disturbance, no damping).
#[test]
fn free_swing_under_constant_thrust_conserves_energy() {
    let params = ModelParams::default();
    let mut plant = PaperPlant::new(params, &swing_start(25f64.to_radians()), 1e-3);
    let cmd = Command {
        thrust: 2.0,
        body_rates: Vector3::zeros(),
    };
    let invariant = |p: &PaperPlant| p.energy() + cmd.thrust * p.measurement().quad_position.z;
    let e0 = invariant(&plant);
    let mut worst = 0.0_f64;
    for _ in 0..10_000 {
        plant.advance(&cmd, &ExternalForces::default(), 1e-3);
        worst = worst.max((invariant(&plant) - e0).abs());
    }
    let swing_energy = params.m_l * params.g * params.ell * (1.0 - 25f64.to_radians().cos());
    eprintln!("energy invariant drift {worst:e} J (swing energy {swing_energy:e} J)");
    assert!(
        worst < 1e-9 * swing_energy.max(1.0),
        "invariant drifted by {worst:e} J"
    );
}

/// Under hover thrust the centre of mass stays put and the relative coordinate `ℓ n` is a
/// pendulum in the effective field `(m_Q + m_L) g/m_Q`: period `2π √(m_Q ℓ / ((m_Q + m_L) g))`.
#[test]
fn small_swing_period_matches_two_body_pendulum_theory() {
    let params = ModelParams::default();
    let mut plant = PaperPlant::new(params, &swing_start(2f64.to_radians()), 1e-3);
    let cmd = hover_command(&params);
    let dt = 1e-4;
    let mut crossings = Vec::new();
    let mut prev = plant.measurement();
    for i in 1..=100_000 {
        plant.advance(&cmd, &ExternalForces::default(), dt);
        let m = plant.measurement();
        let (a, b) = (
            (prev.quad_position - prev.load_position).x,
            (m.quad_position - m.load_position).x,
        );
        if a > 0.0 && b <= 0.0 {
            crossings.push((i - 1) as f64 * dt + dt * a / (a - b));
        }
        prev = m;
    }
    let periods = (crossings.len() - 1) as f64;
    let measured = (crossings.last().unwrap() - crossings[0]) / periods;
    let ModelParams { m_q, m_l, ell, g } = params;
    let theory = 2.0 * std::f64::consts::PI * (m_q * ell / ((m_q + m_l) * g)).sqrt();
    // amplitude correction 1 + θ0²/16 is 8e-5 at 2°.
    eprintln!(
        "pendulum period {measured} s, theory {theory} s, relative {:e}",
        measured / theory - 1.0
    );
    assert!(
        (measured / theory - 1.0).abs() < 2e-4,
        "period {measured} s vs theory {theory} s"
    );
    // and the centre of mass does not move
    let m = plant.measurement();
    let com = (m.quad_position * m_q + m.load_position * m_l) / (m_q + m_l);
    let com0 = (swing_start(2f64.to_radians()).cable_direction * ell * m_q) / (m_q + m_l);
    assert!(
        (com - com0).norm() < 1e-9,
        "centre of mass moved {:e} m",
        (com - com0).norm()
    );
}

#[test]
fn static_hover_tension_is_the_load_weight() {
    let params = ModelParams::default();
    let mut plant = PaperPlant::new(
        params,
        &InitialState {
            load_position: Vector3::zeros(),
            ..Default::default()
        },
        1e-3,
    );
    plant.advance(&hover_command(&params), &ExternalForces::default(), 1e-3);
    assert!((plant.tension() - params.m_l * params.g).abs() < 1e-12);
    assert!((plant.measurement().quad_position + e3() * params.ell).norm() < 1e-12);
}
