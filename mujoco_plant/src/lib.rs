//! The quadrotor-slung-load system in MuJoCo 3.17: the higher-fidelity plant that stands in for
//! the paper's experiments (Sec. VII).
//!
//! Needs no MuJoCo (what the independent Rust cross-check, `qsls::plant::rigid`, builds on):
//! - [`vehicle`]: physical parameters (the one source of the MJCF) and the flight controller
//!   (body-rate loop and mixer) that both rigid plants run.
//! - [`state`]: the rigid-model state in the paper's frame, the external forces, the step report
//!   and [`RigidPhysics`], the one step interface of both rigid plants.
//! - [`mjcf`]: the MJCF model and scene, generated from the parameters (text only).
//! - [`frame`]: the one place where MuJoCo's z-up world meets the paper's z-down frame.
//!
//! With the cargo feature `mujoco` (default):
//! - [`plant`]: the MuJoCo plant.

pub mod frame;
pub mod mjcf;
#[cfg(feature = "mujoco")]
pub mod plant;
pub mod state;
pub mod vehicle;

#[cfg(feature = "mujoco")]
pub use plant::MujocoPlant;
pub use state::{ExternalForces, RigidPhysics, RigidState, StepReport};
pub use vehicle::{
    Airframe, FlightController, Integrator, MujocoOptions, RateLoopParams, VehicleParams,
};
