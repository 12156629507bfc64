//! A tight loop of controller updates, for profilers (`perf record`, `valgrind --tool=callgrind`).
use controller::trajectory::{ConstantSpeed, Viviani};
use controller::{Controller, ModelParams, Trajectory, UdeController, UdeParams};
use nalgebra::Vector3;
use qsls::plant::Plant;
use qsls::plant::analytic::{InitialState, PaperPlant};

fn main() {
    let traj = ConstantSpeed::new(Viviani, 0.5, Vector3::zeros());
    let plant = PaperPlant::new(ModelParams::default(), &InitialState::default(), 1e-3);
    let m = plant.measurement();
    let reference = traj.sample(1.0);
    let mut ctl = UdeController::new(UdeParams::default());
    let mut acc = 0.0;
    for i in 0..200_000 {
        acc += ctl
            .update(i as f64 * 1e-3, &m, &reference)
            .unwrap()
            .command
            .thrust;
    }
    println!("{acc}");
}
