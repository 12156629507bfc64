//! Plants: what the controller flies. One interface, several fidelities.
//!
//! - [`analytic::PaperPlant`]: the model of Sec. III, eqs (3)-(5) with `Ṙ = R S(ω_Q)`.
//! - `mujoco_plant::MujocoPlant` (cargo feature `mujoco`): MuJoCo 3.17: rigid quadrotor with
//!   rotors, a tendon cable, the load.
//! - [`rigid::RigidPlant`]: the same physics as MuJoCo's, written independently (the
//!   cross-check; it builds and runs without MuJoCo).
//!
//! Every plant steps at its own fixed [`Plant::timestep`]; the runner decides how many steps
//! make a control period.

pub mod analytic;
#[cfg(feature = "mujoco")]
pub mod mujoco;
pub mod rigid;

use controller::{Command, Measurement};
pub use mujoco_plant::{ExternalForces, StepReport};

/// A simulated quadrotor with a slung load.
pub trait Plant {
    /// The true state, as a measurement in the paper's frame.
    fn measurement(&self) -> Measurement;
    /// Advance by one [`Plant::timestep`], holding the command and the external forces.
    /// The report's tension is the cable's during the step [N] (negative: the taut analytic
    /// model needed a push).
    fn step(&mut self, command: &Command, forces: &ExternalForces) -> StepReport;
    /// The plant's step [s].
    fn timestep(&self) -> f64;
    /// Simulation time [s].
    fn time(&self) -> f64;
    /// `analytic`, `rigid`, `mujoco`.
    fn name(&self) -> &'static str;
}
