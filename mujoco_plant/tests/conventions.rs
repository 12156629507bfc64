//! The MuJoCo boundary: frames, signs and equilibria, each against what physics says.
#![cfg(feature = "mujoco")]

use controller::math::{e3, exp_so3, yaw_of};
use mujoco_plant::{ExternalForces, MujocoPlant, RateLoopParams, RigidState, VehicleParams};
use nalgebra::{Matrix3, Vector3};

const DT: f64 = 1e-3;

fn hover_state(v: &VehicleParams) -> RigidState {
    RigidState::hanging(
        Vector3::new(0.0, 0.0, -1.0),
        Vector3::zeros(),
        -e3(),
        Vector3::zeros(),
        Matrix3::identity(),
        v.model.ell,
        &Vector3::from(v.airframe.tether_offset),
        v.hover_rotor_thrust(),
    )
}

fn plant(v: &VehicleParams) -> MujocoPlant {
    MujocoPlant::new(*v, RateLoopParams::default(), DT, &hover_state(v)).expect("model builds")
}

fn hover_cmd(v: &VehicleParams) -> controller::Command {
    controller::Command {
        thrust: 4.0 * v.hover_rotor_thrust(),
        body_rates: Vector3::zeros(),
    }
}

#[test]
fn state_round_trips_through_mujoco() {
    let v = VehicleParams::default();
    let mut p = plant(&v);
    let mut s = hover_state(&v);
    s.attitude = exp_so3(&Vector3::new(0.1, -0.2, 0.7));
    s.v_q = Vector3::new(0.1, 0.2, -0.3);
    s.body_rates = Vector3::new(0.4, -0.5, 0.6);
    s.v_l = Vector3::new(-0.05, 0.0, 0.02);
    p.set_state(&s);
    let back = p.state();
    assert!((back.p_q - s.p_q).norm() < 1e-12 && (back.p_l - s.p_l).norm() < 1e-12);
    assert!((back.v_q - s.v_q).norm() < 1e-12 && (back.body_rates - s.body_rates).norm() < 1e-12);
    assert!((back.attitude - s.attitude).abs().max() < 1e-12);
}

#[test]
fn hover_is_an_equilibrium_and_the_tension_is_the_load_weight() {
    let v = VehicleParams::default();
    let mut p = plant(&v);
    let start = p.state();
    for _ in 0..2000 {
        p.step(&hover_cmd(&v), &ExternalForces::default());
    }
    let s = p.state();
    let drift = (s.p_q - start.p_q).norm().max((s.p_l - start.p_l).norm());
    assert!(drift < 1e-3, "hover drifted {drift} m in 2 s");
    let weight = v.model.m_l * v.model.g;
    let tension = p.report().tension;
    assert!(
        (tension / weight - 1.0).abs() < 5e-3,
        "tension {tension} N vs m_L g = {weight} N"
    );
    assert!(!p.report().slack);
    assert_eq!(p.warnings(), 0);
}

#[test]
fn a_push_along_plus_x_moves_along_plus_x_and_gravity_pulls_along_plus_e3() {
    let v = VehicleParams::default();
    let mut p = plant(&v);
    let x0 = p.state().p_l.x;
    for _ in 0..200 {
        p.step(
            &hover_cmd(&v),
            &ExternalForces {
                load: Vector3::new(0.05, 0.0, 0.0),
                quad: Vector3::new(0.2, 0.0, 0.0),
            },
        );
    }
    assert!(p.state().p_l.x > x0 + 1e-3 && p.state().p_q.x > x0 + 1e-3);
    // no thrust: everything falls along +e3 (down) at g
    let mut p = plant(&v);
    let z0 = p.state().p_q.z;
    let cmd = controller::Command {
        thrust: 0.0,
        body_rates: Vector3::zeros(),
    };
    let mut q = plant(&v);
    let st = {
        let mut s = q.state();
        s.rotor_thrusts = nalgebra::Vector4::zeros();
        s
    };
    q.set_state(&st);
    for _ in 0..100 {
        q.step(&cmd, &ExternalForces::default());
    }
    let fall = q.state().p_q.z - z0;
    let free_fall = 0.5 * v.model.g * 0.1 * 0.1;
    assert!(
        (fall / free_fall - 1.0).abs() < 1e-2,
        "fell {fall} m, free fall {free_fall} m"
    );
    p.step(&hover_cmd(&v), &ExternalForces::default());
}

#[test]
fn positive_yaw_rate_command_turns_positive_yaw() {
    // ψ = atan2(R21, R11), a rotation about e3 (down): positive ψ turns x toward y (right).
    let v = VehicleParams::default();
    let mut p = plant(&v);
    let cmd = controller::Command {
        thrust: 4.0 * v.hover_rotor_thrust(),
        body_rates: Vector3::new(0.0, 0.0, 0.5),
    };
    for _ in 0..1000 {
        p.step(&cmd, &ExternalForces::default());
    }
    let s = p.state();
    assert!(s.body_rates.z > 0.3, "body rate {}", s.body_rates.z);
    let psi = yaw_of(&s.attitude);
    assert!(psi > 0.2, "yaw {psi}");
}

#[test]
fn free_joint_angular_velocity_is_body_frame() {
    // A quadrotor yawed 90° and rolling about its own x axis: the paper-frame attitude rate
    // Ṙ = R S(Ω) with Ω the body rates read back from qvel.
    let v = VehicleParams::default();
    let mut p = plant(&v);
    let mut s = hover_state(&v);
    s.attitude = exp_so3(&Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2));
    s.body_rates = Vector3::new(1.0, 0.0, 0.0);
    p.set_state(&s);
    let r0 = p.state().attitude;
    let cmd = controller::Command {
        thrust: 4.0 * v.hover_rotor_thrust(),
        body_rates: Vector3::new(1.0, 0.0, 0.0),
    };
    p.step(&cmd, &ExternalForces::default());
    let r1 = p.state().attitude;
    let dt = DT;
    let rdot = (r1 - r0) / dt;
    let omega_body = r0.transpose() * rdot; // ≈ S(Ω)
    let measured = Vector3::new(omega_body[(2, 1)], omega_body[(0, 2)], omega_body[(1, 0)]);
    assert!(
        (measured - Vector3::new(1.0, 0.0, 0.0)).norm() < 0.02,
        "Ω from Ṙ: {measured:?}"
    );
}

/// Position [m] and velocity [m/s] of the centre of mass of quadrotor and load.
fn centre_of_mass(v: &VehicleParams, s: &RigidState) -> (Vector3<f64>, Vector3<f64>) {
    let (m_q, m_l) = (v.model.m_q, v.model.m_l);
    let total = m_q + m_l;
    (
        (s.p_q * m_q + s.p_l * m_l) / total,
        (s.v_q * m_q + s.v_l * m_l) / total,
    )
}

/// The whole system pushed by forces in proportion to its masses, `d = m a`, with the rotors at
/// hover: its centre of mass accelerates uniformly at `a` (the cable's forces are internal), so
/// from any state the plant reports, `p(t₁ + τ) = p₁ + v₁ τ + a τ²/2` and `v = v₁ + a τ`. Every
/// integrator here reproduces that to round-off, but only if the state it reports puts the
/// velocity at the state's time: Euler and implicitfast store it half a step behind (`plant.rs`),
/// and read raw it would put the positions `h a τ/2` (0.56 mm at 1 s) ahead. The reference starts
/// two steps after the push begins: in the step where a force jumps, a staggered integrator's
/// velocity reading is off by `h Δa/4` (`plant.rs`).
#[test]
fn uniform_acceleration_of_the_centre_of_mass_is_exact_with_every_integrator() {
    use mujoco_plant::Integrator;
    let a = Vector3::new(1.0, 0.5, -0.2);
    for integrator in [Integrator::Rk4, Integrator::Euler, Integrator::Implicitfast] {
        let mut v = VehicleParams::default();
        v.mujoco.integrator = integrator;
        let (m_q, m_l) = (v.model.m_q, v.model.m_l);
        let centre = |s: &RigidState| centre_of_mass(&v, s);
        let mut p = plant(&v);
        let forces = ExternalForces {
            load: a * m_l,
            quad: a * m_q,
        };
        p.step(&hover_cmd(&v), &forces);
        p.step(&hover_cmd(&v), &forces);
        let (p1, v1) = centre(&p.state());
        for _ in 0..1000 {
            p.step(&hover_cmd(&v), &forces);
        }
        let tau = 1000.0 * DT;
        let (p2, v2) = centre(&p.state());
        let position = (p2 - p1 - v1 * tau - a * tau * tau / 2.0).norm();
        let velocity = (v2 - v1 - a * tau).norm();
        assert!(
            position < 1e-9 && velocity < 1e-9,
            "{integrator:?}: centre of mass {position} m and {velocity} m/s off"
        );
    }
}

/// An impulse `J` on the load, as the force `J/h` held over one step: the centre of mass then
/// moves at `J/M` and has moved `h J/2M` during the step, so `p(τ) = p₀ + (J/M)(τ − h/2)`. A
/// staggered integrator given the whole force in that one step would put it `h J/2M` ahead for
/// good (`plant.rs` splits a held force over two steps instead).
#[test]
fn an_impulse_moves_the_centre_of_mass_as_a_held_force_does_with_every_integrator() {
    use mujoco_plant::Integrator;
    let impulse = Vector3::new(0.05, -0.02, 0.01);
    for integrator in [Integrator::Rk4, Integrator::Euler, Integrator::Implicitfast] {
        let mut v = VehicleParams::default();
        v.mujoco.integrator = integrator;
        let total = v.model.m_q + v.model.m_l;
        let centre = |s: &RigidState| centre_of_mass(&v, s);
        let mut p = plant(&v);
        let (p0, _) = centre(&p.state());
        let strike = ExternalForces {
            load: impulse / DT,
            quad: Vector3::zeros(),
        };
        p.step(&hover_cmd(&v), &strike);
        for _ in 0..1000 {
            p.step(&hover_cmd(&v), &ExternalForces::default());
        }
        let tau = 1001.0 * DT;
        let (p1, v1) = centre(&p.state());
        let position = (p1 - p0 - impulse / total * (tau - DT / 2.0)).norm();
        let velocity = (v1 - impulse / total).norm();
        assert!(
            position < 1e-9 && velocity < 1e-9,
            "{integrator:?}: centre of mass {position} m and {velocity} m/s off"
        );
    }
}
