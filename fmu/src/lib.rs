//! The UDE controller as an FMI 2.0 Co-Simulation FMU.
//!
//! - [`variables`]: the one table of FMI variables (value references, units, causality).
//! - [`description`]: `modelDescription.xml`, GUID, documentation, generated from the table.
//! - [`model`]: the model: variables to and from the controller; sampling inside `doStep`.
//! - [`instance`]: one instance: state machine, logging (safe Rust).
//! - [`snapshot`]: the serialised FMU state format.
//! - [`fmi2`]: the 34 exported C functions, each guarded.
//! - `host` (feature `host`, for tests and benchmarks): a minimal Rust host that loads the
//!   built library through the C ABI.

pub mod description;
pub mod fmi2;
#[cfg(feature = "host")]
pub mod host;
pub mod instance;
pub mod model;
pub mod snapshot;
pub mod variables;
