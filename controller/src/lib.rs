//! The UDE-based robust controller for a quadrotor with a cable-slung load, and its vocabulary.
//!
//! - [`math`]: `S(·)`, `Π(·)`, rotations (Sec. II).
//! - [`jet`]: truncated Taylor arithmetic for exact time derivatives.
//! - [`trajectory`]: load references with derivatives to order 5, Definition 1.
//! - [`params`]: masses, cable length, gains, law options, with the paper's defaults.
//! - [`types`]: measurement, command, diagnostics, the [`types::Controller`] interface.
//! - [`ude`]: the control law, eqs (10)-(21) as corrected in design.md §8.
//! - [`geometric`]: the baseline of Sreenath, Lee and Kumar (CDC 2013).
//!
//! Frame: the paper's inertial frame, `e3` down, gravity `+g e3`. No I/O in this crate.

pub mod geometric;
pub mod jet;
pub mod math;
pub mod params;
pub mod trajectory;
pub mod types;
pub mod ude;

pub use geometric::{GeometricController, GeometricGains, GeometricParams};
pub use params::{CableFeedforward, DerivativeModel, Gains, LawOptions, ModelParams, UdeParams};
pub use trajectory::{Trajectory, TrajectoryPoint};
pub use types::{Command, ControlError, ControlOutput, Controller, Diagnostics, Measurement};
pub use ude::UdeController;
