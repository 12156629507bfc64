//! The quadrotor-slung-load system in MuJoCo 3.17: the higher-fidelity plant that stands in for
//! the paper's experiments (Sec. VII).
//!
//! - [`vehicle`]: physical parameters (the one source of the MJCF) and the flight controller
//!   (body-rate loop and mixer) that both rigid plants run.
//! - [`mjcf`]: the MJCF model and scene, generated from the parameters.
//! - [`frame`]: the one place where MuJoCo's z-up world meets the paper's z-down frame.
//! - [`state`]: the rigid-model state in the paper's frame.
//! - [`plant`]: the MuJoCo plant.

pub mod frame;
pub mod mjcf;
pub mod plant;
pub mod state;
pub mod vehicle;

pub use plant::MujocoPlant;
pub use state::{RigidState, StepReport};
pub use vehicle::{Airframe, FlightController, RateLoopParams, VehicleParams};
