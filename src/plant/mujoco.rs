//! The MuJoCo plant behind the runner's [`Plant`] interface.

use super::{ExternalForces, Plant};
use controller::{Command, Measurement};
use mujoco_plant::{MujocoPlant, StepReport};

/// MuJoCo, stepped at its own timestep inside each plant step of the runner.
pub struct MujocoFlight {
    pub sim: MujocoPlant,
    /// Lowest tension and any saturation over the last [`Plant::step`].
    pub last: StepReport,
}

impl MujocoFlight {
    pub fn new(sim: MujocoPlant) -> Self {
        let last = sim.report();
        MujocoFlight { sim, last }
    }
}

impl Plant for MujocoFlight {
    fn measurement(&self) -> Measurement {
        self.sim.state().measurement()
    }

    fn step(&mut self, command: &Command, forces: &ExternalForces, dt: f64) {
        let n = (dt / self.sim.timestep()).round().max(1.0) as usize;
        let mut worst = StepReport {
            tension: f64::INFINITY,
            slack: false,
            saturated: false,
        };
        for _ in 0..n {
            self.sim.step(command, &forces.load, &forces.quad);
            let r = self.sim.report();
            worst.tension = worst.tension.min(r.tension);
            worst.slack |= r.slack;
            worst.saturated |= r.saturated;
        }
        self.last = worst;
    }

    fn time(&self) -> f64 {
        self.sim.time()
    }

    fn tension(&self) -> f64 {
        self.last.tension
    }

    fn name(&self) -> &'static str {
        "mujoco"
    }
}
