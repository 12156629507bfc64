//! The rigid plant on its own: it builds and runs with no MuJoCo anywhere
//! (`cargo test -p qsls --no-default-features --test rigid_plant`). Its agreement with MuJoCo
//! is in `plant_crosscheck.rs`.

use controller::math::e3;
mod common;

use common::{hanging, hover};
use controller::Command;
use mujoco_plant::{RateLoopParams, RigidPhysics, VehicleParams};
use nalgebra::Vector3;
use qsls::plant::rigid::RigidPlant;
use qsls::plant::{ExternalForces, Plant};

const DT: f64 = 1e-3;

#[test]
fn one_plant_step_is_one_physics_step_of_the_plants_own_timestep() {
    let v = VehicleParams::default();
    let mut rg = RigidPlant::new(
        v,
        RateLoopParams::default(),
        DT,
        &hanging(&v, Vector3::zeros(), Vector3::zeros(), -e3()),
    )
    .unwrap();
    for _ in 0..10 {
        rg.step(&hover(&v), &ExternalForces::default());
    }
    assert_eq!(rg.timestep(), DT);
    assert!((Plant::time(&rg) - 10.0 * DT).abs() < 1e-15);
}

#[test]
fn hover_push_and_yaw_conventions_hold_in_the_rigid_plant_too() {
    let v = VehicleParams::default();
    let s = hanging(&v, Vector3::new(0.0, 0.0, -1.0), Vector3::zeros(), -e3());
    let mut rg = RigidPlant::new(v, RateLoopParams::default(), DT, &s).unwrap();
    for _ in 0..2000 {
        rg.physics_step(&hover(&v), &ExternalForces::default());
    }
    assert!(
        (rg.state.p_q - s.p_q).norm() < 1e-9 && (rg.state.p_l - s.p_l).norm() < 1e-9,
        "hover drifted"
    );
    let mut push = RigidPlant::new(v, RateLoopParams::default(), DT, &s).unwrap();
    let f = ExternalForces {
        load: Vector3::new(0.05, 0.0, 0.0),
        quad: Vector3::new(0.2, 0.0, 0.0),
    };
    for _ in 0..200 {
        push.physics_step(&hover(&v), &f);
    }
    assert!(push.state.p_l.x > 1e-3 && push.state.p_q.x > 1e-3);
    let mut yaw = RigidPlant::new(v, RateLoopParams::default(), DT, &s).unwrap();
    let cmd = Command {
        thrust: 4.0 * v.hover_rotor_thrust(),
        body_rates: Vector3::new(0.0, 0.0, 0.5),
    };
    for _ in 0..1000 {
        yaw.physics_step(&cmd, &ExternalForces::default());
    }
    assert!(controller::math::yaw_of(&yaw.state.attitude) > 0.2);
}

#[test]
fn rigid_plant_refuses_a_non_positive_or_nan_timestep_by_name() {
    let v = VehicleParams::default();
    let s = hanging(&v, Vector3::new(0.0, 0.0, -1.0), Vector3::zeros(), -e3());
    for dt in [0.0, -1e-3, f64::NAN] {
        let e = RigidPlant::new(v, RateLoopParams::default(), dt, &s)
            .err()
            .unwrap();
        assert!(e.contains("timestep must be positive"), "{e}");
    }
}

#[test]
fn static_hover_tension_is_the_load_weight() {
    let v = VehicleParams::default();
    let mut rg = RigidPlant::new(
        v,
        RateLoopParams::default(),
        DT,
        &hanging(&v, Vector3::new(0.0, 0.0, -1.0), Vector3::zeros(), -e3()),
    )
    .unwrap();
    let mut last = None;
    for _ in 0..1000 {
        last = Some(rg.step(&hover(&v), &ExternalForces::default()));
    }
    let report = last.unwrap();
    let weight = v.model.m_l * v.model.g;
    assert!(!report.slack && !report.saturated);
    assert!(
        (report.tension / weight - 1.0).abs() < 1e-9,
        "{} vs {weight}",
        report.tension
    );
}

/// Built without the `mujoco` feature, `--plant mujoco` is refused by name, not a link error.
#[cfg(not(feature = "mujoco"))]
#[test]
fn a_build_without_mujoco_refuses_the_mujoco_plant_and_flies_the_rigid_one() {
    use controller::Choice;
    let s = qsls::scenario::load_with(
        "hover",
        &["duration_s=1".into(), "window_s=[0,1]".into()],
        &qsls::scenario::Overrides {
            plant: Some(qsls::scenario::PlantKind::Mujoco),
            controller: None,
            ..Default::default()
        },
    )
    .unwrap();
    let e = s.run().err().expect("no MuJoCo in this build");
    assert!(
        matches!(e, qsls::plant::PlantError::MujocoNotBuilt),
        "{e:?}"
    );
    assert!(e.to_string().contains("built without MuJoCo"), "{e}");
    let mut rigid = s.clone();
    rigid.plant.kind = qsls::scenario::PlantKind::Rigid;
    let run = rigid.run().unwrap();
    assert_eq!(run.summary.plant, qsls::scenario::PlantKind::Rigid.name());
    assert!(!run.summary.diverged);
}
