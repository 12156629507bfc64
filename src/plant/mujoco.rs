//! The MuJoCo plant behind the runner's [`Plant`] interface.

use super::{ExternalForces, Plant, StepReport};
use controller::{Command, Measurement};
use mujoco_plant::{MujocoPlant, RigidPhysics};

impl Plant for MujocoPlant {
    fn measurement(&self) -> Measurement {
        self.state().measurement()
    }

    fn step(&mut self, command: &Command, forces: &ExternalForces) -> StepReport {
        self.physics_step(command, forces)
    }

    fn timestep(&self) -> f64 {
        MujocoPlant::timestep(self)
    }

    fn time(&self) -> f64 {
        MujocoPlant::time(self)
    }

    fn name(&self) -> &'static str {
        "mujoco"
    }
}
