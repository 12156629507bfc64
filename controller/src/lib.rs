//! The UDE-based robust controller for a quadrotor with a cable-slung load, and its vocabulary.
//!
//! - [`math`]: `S(·)`, `Π(·)`, rotations (Sec. II).
//! - [`jet`]: truncated Taylor arithmetic for exact time derivatives.
//! - [`trajectory`]: load references with derivatives to order 5, Definition 1.
//! - [`params`]: masses, cable length, gains, law options, with the paper's defaults; their
//!   units and ranges as data in [`fields`].
//! - [`law`]: [`LawSpec`], which law flies and with what: the one list of laws.
//! - [`trajectory_spec`]: [`TrajectorySpec`], the load reference as data.
//! - [`choice`]: closed sets of named choices (laws, models, trajectory kinds), one list each.
//! - [`state`]: the byte format of a controller's saved state.
//! - [`types`]: measurement, command, diagnostics, the [`types::Controller`] interface.
//! - [`ude`]: the control law, eqs (10)-(21) as corrected in docs/control-law.md.
//! - [`predictor`], [`velocity_observer`], [`estimators`]: what the law estimates beside the
//!   UDEs (the attitude still owed, the velocities without the filter's lag, `ℓ`, `m_L`).
//! - [`geometric`]: the baseline of Sreenath, Lee and Kumar (CDC 2013).
//!
//! Frame: the paper's inertial frame, `e3` down, gravity `+g e3`. No I/O in this crate.

pub mod choice;
pub mod estimators;
pub mod fields;
pub mod geometric;
pub mod jet;
pub mod law;
pub mod math;
pub mod params;
pub mod predictor;
pub mod state;
pub mod trajectory;
pub mod trajectory_spec;
pub mod types;
pub mod ude;
pub mod velocity_observer;

pub use choice::Choice;
pub use geometric::{GeometricController, GeometricGains, GeometricParams};
pub use law::{LawKind, LawSpec};
pub use params::{
    AttitudePrediction, CableFeedforward, CableLengthSource, DerivativeModel, GainSchedule, Gains,
    LawOptions, LoadMassSource, ModelParams, UdeParams, VelocityEstimate,
};
pub use trajectory::{Trajectory, TrajectoryPoint};
pub use trajectory_spec::{TrajectoryKind, TrajectorySpec};
pub use types::{
    Command, ControlError, ControlOutput, Controller, Diagnostics, GeometricTerms, LawTerms,
    Measurement, UdeTerms,
};
pub use ude::UdeController;
