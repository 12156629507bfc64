//! Plants: what the controller flies. One interface, several fidelities.
//!
//! - [`analytic::PaperPlant`]: the model of Sec. III, eqs (3)-(5) with `Ṙ = R S(ω_Q)`.
//! - [`mujoco::MujocoFlight`]: MuJoCo 3.17: rigid quadrotor with rotors, a tendon cable, the load.
//! - [`rigid::RigidPlant`]: the same physics as MuJoCo's, written independently (cross-check).

pub mod analytic;
pub mod mujoco;
pub mod rigid;

use controller::{Command, Measurement};
use nalgebra::Vector3;

/// External forces on the two bodies, inertial frame (`e3` down) [N], held over a step.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ExternalForces {
    /// `d_L`: on the load.
    pub load: Vector3<f64>,
    /// `d_Q`: on the quadrotor (at its centre of mass).
    pub quad: Vector3<f64>,
}

/// A simulated quadrotor with a slung load.
pub trait Plant {
    /// The true state, as a measurement in the paper's frame.
    fn measurement(&self) -> Measurement;
    /// Advance by `dt` [s], holding the command and the external forces.
    fn step(&mut self, command: &Command, forces: &ExternalForces, dt: f64);
    /// Simulation time [s].
    fn time(&self) -> f64;
    /// Cable tension `T_L` during the last step [N] (negative: the taut model needed a push).
    fn tension(&self) -> f64;
    /// `analytic`, `rigid`, `mujoco`.
    fn name(&self) -> &'static str;
}
