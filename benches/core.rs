//! Criterion benchmarks: one controller update, one plant step, a whole 60 s `sim-lissajous`.

use controller::trajectory::{ConstantSpeed, Viviani};
use controller::{
    Controller, GeometricController, GeometricParams, ModelParams, Trajectory, UdeController,
    UdeParams,
};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;
use qsls::plant::analytic::{InitialState, PaperPlant};
use qsls::plant::{ExternalForces, Plant};
use std::hint::black_box;
use std::time::Duration;

fn controller_update(c: &mut Criterion) {
    let traj = ConstantSpeed::new(Viviani, 0.5, Vector3::zeros());
    let plant = PaperPlant::new(ModelParams::default(), &InitialState::default(), 1e-3);
    let m = plant.measurement();
    let reference = traj.sample(1.0);
    let mut ctl = UdeController::new(UdeParams::default());
    ctl.update(0.0, &m, &reference).unwrap();
    let mut t = 0.0;
    c.bench_function("controller_update", |b| {
        b.iter(|| {
            t += 1e-3;
            black_box(ctl.update(t, black_box(&m), black_box(&reference)).unwrap())
        })
    });
    let mut geometric = GeometricController::new(GeometricParams::default());
    let mut tg = 0.0;
    c.bench_function("geometric_controller_update", |b| {
        b.iter(|| {
            tg += 1e-3;
            black_box(
                geometric
                    .update(tg, black_box(&m), black_box(&reference))
                    .unwrap(),
            )
        })
    });
    c.bench_function("trajectory_sample_lissajous", |b| {
        b.iter(|| black_box(traj.sample(black_box(12.345))))
    });
}

fn plant_step(c: &mut Criterion) {
    let mut plant = PaperPlant::new(ModelParams::default(), &InitialState::default(), 1e-4);
    let cmd = controller::Command {
        thrust: 2.55,
        body_rates: Vector3::new(0.01, -0.02, 0.0),
    };
    let f = ExternalForces::default();
    c.bench_function("plant_step_analytic", |b| {
        b.iter(|| plant.step(black_box(&cmd), black_box(&f)))
    });
    // the rigid plant (the MuJoCo cross-check) at hover, 1 ms: one physics step
    let s = qsls::scenario::load("hover", &[]).unwrap();
    let v = mujoco_plant::VehicleParams::default();
    let mut rigid = qsls::plant::rigid::RigidPlant::new(
        v,
        mujoco_plant::RateLoopParams::default(),
        1e-3,
        &s.rigid_initial_state(),
    )
    .unwrap();
    let hover = controller::Command {
        thrust: 4.0 * v.hover_rotor_thrust(),
        body_rates: Vector3::zeros(),
    };
    c.bench_function("plant_step_rigid", |b| {
        b.iter(|| rigid.step(black_box(&hover), black_box(&f)))
    });
}

fn whole_run(c: &mut Criterion) {
    let s = qsls::scenario::load("sim-lissajous", &[]).unwrap();
    let mut g = c.benchmark_group("whole_run");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("sim_lissajous_60s_1khz", |b| {
        b.iter(|| black_box(s.run().unwrap().summary.mean_load_error_m))
    });
    g.finish();
}

criterion_group!(benches, controller_update, plant_step, whole_run);

/// The MuJoCo plant with its default integrator (Euler) and with RK4 (`_rk4`), back to back.
fn mujoco(c: &mut Criterion) {
    use mujoco_plant::{Integrator, MujocoPlant, RateLoopParams, VehicleParams};
    let s = qsls::scenario::load("hover", &[]).unwrap();
    let zero = ExternalForces::default();
    for (suffix, integrator) in [("", Integrator::Euler), ("_rk4", Integrator::Rk4)] {
        let mut v = VehicleParams::default();
        v.mujoco.integrator = integrator;
        let cmd = controller::Command {
            thrust: 4.0 * v.hover_rotor_thrust(),
            body_rates: Vector3::zeros(),
        };
        // the same hover state for both: what the plant adds is the rate loop, mixer, forces,
        // readout
        let mut plant =
            MujocoPlant::new(v, RateLoopParams::default(), 1e-3, &s.rigid_initial_state()).unwrap();
        c.bench_function(&format!("mujoco_plant_step{suffix}"), |b| {
            b.iter(|| plant.step(black_box(&cmd), &zero))
        });
        let mut bare =
            MujocoPlant::new(v, RateLoopParams::default(), 1e-3, &s.rigid_initial_state()).unwrap();
        bare.data_mut().ctrl_mut().fill(v.hover_rotor_thrust());
        c.bench_function(&format!("mujoco_bare_mj_step{suffix}"), |b| {
            b.iter(|| bare.data_mut().step())
        });
        let run = qsls::scenario::load(
            "sim-lissajous",
            &[
                "plant.kind=\"mujoco\"".to_string(),
                format!("plant.mujoco.integrator=\"{integrator}\""),
            ],
        )
        .unwrap();
        let mut g = c.benchmark_group("whole_run");
        g.sample_size(10).measurement_time(Duration::from_secs(20));
        g.bench_function(&format!("sim_lissajous_60s_mujoco_1khz{suffix}"), |b| {
            b.iter(|| black_box(run.run().unwrap().summary.mean_load_error_m))
        });
        g.finish();
    }
}

criterion_group!(mujoco_benches, mujoco);
criterion_main!(benches, mujoco_benches);
