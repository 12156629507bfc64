//! The geometric baseline (Sreenath, Lee & Kumar, CDC 2013) against truths written out here
//! independently of its jets: finite differences of the flat outputs, and the flat inputs on a
//! perfectly tracked reference.

use controller::geometric::flat_feedforward;
use controller::math::e3;
use controller::trajectory::{ConstantSpeed, FigureEight, Viviani};
use controller::{
    ControlError, Controller, GeometricController, GeometricParams, Measurement, ModelParams,
    Trajectory,
};
use nalgebra::{Matrix3, Vector3};

fn lissajous() -> ConstantSpeed<Viviani> {
    ConstantSpeed::new(Viviani, 1.0, Vector3::zeros())
}

/// `q_d = -(p̈_d - g e3)/‖·‖`, from the plain acceleration (no jets).
fn q_plain(model: &ModelParams, traj: &dyn Trajectory, t: f64) -> Vector3<f64> {
    let a = traj.sample(t).p[2] - e3() * model.g;
    -a / a.norm()
}

fn central<F: Fn(f64) -> Vector3<f64>>(f: F, t: f64, h: f64) -> Vector3<f64> {
    (f(t + h) - f(t - h)) / (2.0 * h)
}

/// The flat thrust vector `F_d = (m_Q + m_L)(p̈_d - g e3) - m_Q ℓ q̈_d`, `q̈_d` by differences.
fn thrust_vector_plain(model: &ModelParams, traj: &dyn Trajectory, t: f64) -> Vector3<f64> {
    let h = 1e-3;
    let q_ddot = (q_plain(model, traj, t + h) - q_plain(model, traj, t) * 2.0
        + q_plain(model, traj, t - h))
        / (h * h);
    (traj.sample(t).p[2] - e3() * model.g) * (model.m_q + model.m_l)
        - q_ddot * (model.m_q * model.ell)
}

/// `R_d = [b1, b3 × b1, b3]` with `b3 = -F_d/‖F_d‖` (body z down) and heading `e1`, built
/// with plain vectors.
fn attitude_plain(model: &ModelParams, traj: &dyn Trajectory, t: f64) -> Matrix3<f64> {
    let f = thrust_vector_plain(model, traj, t);
    let b3 = -f / f.norm();
    let b2 = b3.cross(&Vector3::x()).normalize();
    let b1 = b2.cross(&b3);
    Matrix3::from_columns(&[b1, b2, b3])
}

#[test]
fn flat_cable_direction_rates_match_finite_differences() {
    let model = ModelParams::default();
    for traj in [
        &lissajous() as &dyn Trajectory,
        &ConstantSpeed::new(FigureEight, 0.7, Vector3::zeros()),
    ] {
        for t in [0.3, 2.0, 7.7] {
            let ff = flat_feedforward(&model, &traj.sample(t));
            let h = 1e-4;
            assert!((ff.q[0] - q_plain(&model, traj, t)).norm() < 1e-14);
            let q_dot = central(|s| q_plain(&model, traj, s), t, h);
            let q_ddot = central(|s| flat_feedforward(&model, &traj.sample(s)).q[1], t, h);
            assert!(
                (ff.q[1] - q_dot).norm() < 1e-7 * (1.0 + q_dot.norm()),
                "q̇ at {t}"
            );
            assert!(
                (ff.q[2] - q_ddot).norm() < 1e-6 * (1.0 + q_ddot.norm()),
                "q̈ at {t}"
            );
            let b3 = |s: f64| {
                let f = thrust_vector_plain(&model, traj, s);
                f / f.norm()
            };
            assert!((ff.b3[0] - b3(t)).norm() < 1e-6, "b3 at {t}");
            let b3_dot = central(b3, t, 1e-3);
            assert!(
                (ff.b3[1] - b3_dot).norm() < 1e-4 * (1.0 + b3_dot.norm()),
                "ḃ3 at {t}"
            );
        }
    }
}

#[test]
fn hover_equilibrium_commands_the_weight_and_no_rates() {
    let model = ModelParams::default();
    let mut ctl = GeometricController::new(GeometricParams::default());
    let p = Vector3::new(0.0, 0.0, -1.0);
    let m = Measurement {
        load_position: p,
        load_velocity: Vector3::zeros(),
        quad_position: p - e3() * model.ell,
        quad_velocity: Vector3::zeros(),
        attitude: Matrix3::identity(),
    };
    let out = ctl
        .update(0.0, &m, &controller::TrajectoryPoint::at_rest(p))
        .unwrap();
    let weight = (model.m_q + model.m_l) * model.g;
    assert!((out.command.thrust - weight).abs() < 1e-12 * weight);
    assert!(out.command.body_rates.norm() < 1e-12);
}

/// On the reference, flown exactly (load on `p_d`, cable along `q_d`, attitude `R_d`), every
/// error is zero and the law must command the flat inputs: `T = ‖F_d‖` and the body rate of
/// `R_d`, here from differences of `R_d` built independently.
#[test]
fn on_the_flat_trajectory_the_law_commands_the_flat_inputs() {
    let model = ModelParams::default();
    let traj = lissajous();
    let mut ctl = GeometricController::new(GeometricParams::default());
    for t in [0.5, 3.0, 9.0] {
        let r = traj.sample(t);
        let ff = flat_feedforward(&model, &r);
        let (q, q_dot) = (ff.q[0], ff.q[1]);
        let attitude = attitude_plain(&model, &traj, t);
        let m = Measurement {
            load_position: r.p[0],
            load_velocity: r.p[1],
            quad_position: r.p[0] - q * model.ell,
            quad_velocity: r.p[1] - q_dot * model.ell,
            attitude,
        };
        let out = ctl.update(t, &m, &r).unwrap();
        let f = thrust_vector_plain(&model, &traj, t);
        assert!(
            (out.command.thrust - f.norm()).abs() < 1e-5 * f.norm(),
            "thrust at {t}: {} vs {}",
            out.command.thrust,
            f.norm()
        );
        let h = 1e-3;
        let dr = (attitude_plain(&model, &traj, t + h) - attitude_plain(&model, &traj, t - h))
            / (2.0 * h);
        let w = attitude.transpose() * dr;
        let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
        assert!(
            (out.command.body_rates - omega).norm() < 1e-4 * (1.0 + omega.norm()),
            "rates at {t}: {:?} vs {:?}",
            out.command.body_rates,
            omega
        );
        assert!(out.diagnostics.e_p.norm() < 1e-15);
        assert!((out.diagnostics.n_d + q).norm() < 1e-9, "q_c = q_d at {t}");
    }
}

#[test]
fn bad_input_is_refused_by_name() {
    let mut ctl = GeometricController::new(GeometricParams::default());
    let p = Vector3::new(0.0, 0.0, -1.0);
    let mut m = Measurement {
        load_position: p,
        load_velocity: Vector3::zeros(),
        quad_position: p - e3() * 0.6,
        quad_velocity: Vector3::zeros(),
        attitude: Matrix3::identity(),
    };
    let r = controller::TrajectoryPoint::at_rest(p);
    ctl.update(1.0, &m, &r).unwrap();
    assert_eq!(
        ctl.update(0.5, &m, &r),
        Err(ControlError::TimeWentBackwards {
            previous: 1.0,
            now: 0.5
        })
    );
    m.quad_velocity.x = f64::NAN;
    assert_eq!(
        ctl.update(2.0, &m, &r),
        Err(ControlError::NonFinite("quad_velocity"))
    );
    m.quad_velocity.x = 0.0;
    m.quad_position = p;
    assert_eq!(ctl.update(2.0, &m, &r), Err(ControlError::CableDegenerate));
    let bad = GeometricParams {
        gains: controller::GeometricGains {
            k_q: -1.0,
            ..Default::default()
        },
        ..Default::default()
    };
    assert!(bad.validate().unwrap_err().contains("k_q"));
}
