//! The MuJoCo plant against the rigid analytic plant (the same physics written independently)
//! and against theory. Each test prints its agreement figures (`cargo test -- --nocapture`).
//! The rigid plant's own tests, which need no MuJoCo, are in `rigid_plant.rs`.
#![cfg(feature = "mujoco")]

mod common;

use common::{hanging, hover};
use controller::TrajectorySpec;
use controller::math::e3;
use controller::{Controller, UdeController, UdeParams};
use mujoco_plant::{MujocoPlant, RateLoopParams, RigidPhysics, RigidState, VehicleParams};
use nalgebra::{Matrix3, Vector3};
use qsls::disturbance::{DisturbanceConfig, Disturbances};
use qsls::plant::ExternalForces;
use qsls::plant::rigid::{Cable, RigidPlant};
use qsls::scenario;

const DT: f64 = 1e-3;

fn both(v: &VehicleParams, s: &RigidState) -> (MujocoPlant, RigidPlant) {
    (
        MujocoPlant::new(*v, RateLoopParams::default(), DT, s).unwrap(),
        RigidPlant::new(*v, RateLoopParams::default(), DT, s).unwrap(),
    )
}

fn angle_between(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (((a.transpose() * b).trace() - 1.0) / 2.0)
        .clamp(-1.0, 1.0)
        .acos()
}

#[test]
fn static_hover_tension_is_the_load_weight_in_both_plants() {
    let v = VehicleParams::default();
    let (mut mj, mut rg) = both(
        &v,
        &hanging(&v, Vector3::new(0.0, 0.0, -1.0), Vector3::zeros(), -e3()),
    );
    for _ in 0..1000 {
        mj.step(&hover(&v), &ExternalForces::default());
        rg.physics_step(&hover(&v), &ExternalForces::default());
    }
    let weight = v.model.m_l * v.model.g;
    let (t_mj, t_rg) = (mj.report().tension, rg.tension());
    eprintln!("static tension: MuJoCo {t_mj:.6} N, rigid {t_rg:.6} N, m_L g {weight:.6} N");
    assert!((t_mj / weight - 1.0).abs() < 5e-3, "MuJoCo {t_mj}");
    assert!((t_rg / weight - 1.0).abs() < 5e-3, "rigid {t_rg}");
}

/// Both bodies free under hover thrust: the relative coordinate is a pendulum in the field
/// `(m_Q + m_L) g/m_Q`, period `2π √(m_Q ℓ/((m_Q + m_L) g))`.
#[test]
fn small_swing_period_matches_theory_in_both_plants() {
    let v = VehicleParams::default();
    let th = 2f64.to_radians();
    let n = Vector3::new(th.sin(), 0.0, -th.cos());
    let (mut mj, mut rg) = both(&v, &hanging(&v, Vector3::zeros(), Vector3::zeros(), n));
    let mut crossings = [Vec::new(), Vec::new()];
    let mut prev = [mj.state(), rg.state];
    for i in 1..=8000 {
        mj.step(&hover(&v), &ExternalForces::default());
        rg.physics_step(&hover(&v), &ExternalForces::default());
        for (k, s) in [mj.state(), rg.state].into_iter().enumerate() {
            let (a, b) = ((prev[k].p_q - prev[k].p_l).x, (s.p_q - s.p_l).x);
            if a > 0.0 && b <= 0.0 {
                crossings[k].push((i - 1) as f64 * DT + DT * a / (a - b));
            }
            prev[k] = s;
        }
    }
    let m = &v.model;
    let theory = 2.0 * std::f64::consts::PI * (m.m_q * m.ell / ((m.m_q + m.m_l) * m.g)).sqrt();
    let period = |c: &Vec<f64>| (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64;
    let (p_mj, p_rg) = (period(&crossings[0]), period(&crossings[1]));
    eprintln!("pendulum period: MuJoCo {p_mj:.5} s, rigid {p_rg:.5} s, theory {theory:.5} s");
    assert!((p_mj / theory - 1.0).abs() < 0.01 && (p_rg / theory - 1.0).abs() < 0.01);
    assert!((p_mj / p_rg - 1.0).abs() < 0.01);
}

/// Commands recorded from a closed loop on MuJoCo (with disturbances), replayed open loop into
/// the rigid plant from the same state for 1 s.
#[test]
fn open_loop_replay_agrees_between_mujoco_and_the_rigid_plant() {
    replay(VehicleParams::default(), "centred tether, Euler");
}

/// The same with MuJoCo's RK4, kept by parameter.
#[test]
fn open_loop_replay_agrees_between_mujoco_rk4_and_the_rigid_plant() {
    let mut v = VehicleParams::default();
    v.mujoco.integrator = mujoco_plant::Integrator::Rk4;
    replay(v, "centred tether, RK4");
}

/// With the tether 1 cm forward of and 2 cm below the centre of mass (Fig 1c) the cable torques
/// the quadrotor, and without the outer loop the attitude is unstable (hover thrust alone spins it
/// up to 0.5 rad/s in 0.1 s), so open-loop replay amplifies any difference between MuJoCo's soft
/// cable and the ideal one. Closed loop, the two plants must agree.
#[test]
fn closed_loop_with_an_offset_tether_agrees_between_mujoco_and_rigid() {
    let run = |plant: &str| {
        let sets = [
            format!("plant.kind=\"{plant}\""),
            "plant.airframe.tether_offset=[0.01,0.0,0.02]".to_string(),
            "trajectory.v_d=1.0".to_string(),
        ];
        scenario::load("sim-lissajous", &sets)
            .unwrap()
            .run()
            .unwrap()
    };
    let (mj, rg) = (run("mujoco"), run("rigid"));
    let worst = mj
        .samples
        .iter()
        .zip(&rg.samples)
        .map(|(a, b)| (a.p_l - b.p_l).norm())
        .fold(0.0, f64::max);
    let (em, er) = (mj.summary.mean_load_error_m, rg.summary.mean_load_error_m);
    eprintln!(
        "offset tether, sim-lissajous at 1 m/s: mean load error MuJoCo {:.4} mm, rigid {:.4} mm; load paths within {:.3} mm over 60 s",
        em * 1e3,
        er * 1e3,
        worst * 1e3
    );
    assert!(!mj.summary.diverged && !rg.summary.diverged);
    assert!((em - er).abs() <= 0.1 * er || (em - er).abs() <= 0.002);
    assert!(worst < 5e-3, "load paths differ by {worst} m");
}

fn replay(v: VehicleParams, label: &str) {
    let traj = TrajectorySpec::Lissajous {
        v_d: 1.0,
        offset: [0.0; 3],
    }
    .build();
    let mut ctl = UdeController::new(UdeParams::default());
    let mut dist = Disturbances::new(&DisturbanceConfig::default());
    let mut mj = MujocoPlant::new(
        v,
        RateLoopParams::default(),
        DT,
        &scenario::load("sim-lissajous", &[])
            .unwrap()
            .rigid_initial_state(),
    )
    .unwrap();
    let mut step = |mj: &mut MujocoPlant, k: usize| {
        let t = k as f64 * DT;
        let cmd = ctl
            .update(t, &mj.state().measurement(), &traj.sample(t))
            .unwrap()
            .command;
        let f = dist.forces(t, DT);
        mj.step(&cmd, &f);
        (cmd, f)
    };
    for k in 0..8000 {
        step(&mut mj, k);
    }
    let mut rg = RigidPlant::new(v, RateLoopParams::default(), DT, &mj.state()).unwrap();
    let (mut worst_pos, mut worst_att, mut worst_tension) = (0.0_f64, 0.0_f64, 0.0_f64);
    for k in 8000..9000 {
        let (cmd, f) = step(&mut mj, k);
        rg.physics_step(&cmd, &f);
        let (a, b) = (mj.state(), rg.state);
        worst_pos = worst_pos
            .max((a.p_l - b.p_l).norm())
            .max((a.p_q - b.p_q).norm());
        worst_att = worst_att.max(angle_between(&a.attitude, &b.attitude));
        // both report the tension of the step just taken, evaluated at its start
        let tension_mj = mj.report().tension;
        worst_tension = worst_tension.max((rg.tension() - tension_mj).abs() / tension_mj);
        assert_eq!(rg.cable, Cable::Taut);
    }
    eprintln!(
        "open-loop replay over 1 s ({label}): positions within {:.3} mm, attitude within {:.4} deg, tension within {:.2} %",
        worst_pos * 1e3,
        worst_att.to_degrees(),
        worst_tension * 100.0
    );
    assert!(worst_pos < 1e-3 && worst_att.to_degrees() < 0.5 && worst_tension < 0.02);
}

/// The load thrown up from a hovering quadrotor: the cable goes slack at once and snaps taut
/// again when the load falls back to `ℓ` below the tether point.
#[test]
fn thrown_load_goes_slack_and_re_tautens_at_the_same_time_in_both_plants() {
    let v = VehicleParams::default();
    let mut s = hanging(
        &v,
        Vector3::new(0.0, 0.0, -1.0),
        Vector3::new(0.3, 0.0, -2.0),
        -e3(),
    );
    s.v_q = Vector3::zeros(); // only the load is thrown (up is -e3)
    let (mut mj, mut rg) = both(&v, &s);
    let (mut mj_slack, mut mj_taut) = (None, None);
    for k in 0..1500 {
        mj.step(&hover(&v), &ExternalForces::default());
        rg.physics_step(&hover(&v), &ExternalForces::default());
        let t = (k + 1) as f64 * DT;
        let slack = mj.report().slack;
        if slack && mj_slack.is_none() {
            mj_slack = Some(t);
        }
        if !slack && mj_slack.is_some() && mj_taut.is_none() {
            mj_taut = Some(t);
        }
    }
    let (rs, rt) = (rg.slack_events[0], rg.taut_events[0]);
    let (ms, mt) = (
        mj_slack.expect("MuJoCo saw slack"),
        mj_taut.expect("MuJoCo saw re-taut"),
    );
    eprintln!(
        "slack at MuJoCo {ms:.4} s / rigid {rs:.4} s; re-taut at MuJoCo {mt:.4} s / rigid {rt:.4} s"
    );
    assert!(rt > 0.1, "the cable stayed slack a while ({rt} s)");
    assert!((ms - rs).abs() <= 0.010 && (mt - rt).abs() <= 0.010);
}

#[test]
fn closed_loop_lissajous_agrees_between_mujoco_and_rigid() {
    let run = |plant: &str| {
        scenario::load("sim-lissajous", &[format!("plant.kind=\"{plant}\"")])
            .unwrap()
            .run()
            .unwrap()
            .summary
    };
    let (mj, rg) = (run("mujoco"), run("rigid"));
    eprintln!(
        "sim-lissajous mean load error: MuJoCo {:.4} mm, rigid {:.4} mm",
        mj.mean_load_error_m * 1e3,
        rg.mean_load_error_m * 1e3
    );
    assert!(!mj.diverged && !rg.diverged);
    let diff = (mj.mean_load_error_m - rg.mean_load_error_m).abs();
    assert!(
        diff <= 0.1 * rg.mean_load_error_m || diff <= 0.002,
        "{} vs {}",
        mj.mean_load_error_m,
        rg.mean_load_error_m
    );
}

#[test]
fn mujoco_plant_refuses_a_non_positive_or_nan_timestep_by_name() {
    let v = VehicleParams::default();
    let s = hanging(
        &v,
        Vector3::new(0.0, 0.0, -1.0),
        Vector3::zeros(),
        -Vector3::z(),
    );
    for dt in [0.0, -1e-3, f64::NAN] {
        let mujoco = MujocoPlant::new(v, RateLoopParams::default(), dt, &s)
            .err()
            .unwrap();
        assert!(mujoco.contains("timestep must be positive"), "{mujoco}");
    }
}
