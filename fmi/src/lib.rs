//! The FMI 2.0 Co-Simulation plumbing both qsls FMUs share (the controller, `fmu/`, and the
//! plant, `plant_fmu/`): each FMU crate keeps only its model's equations and variable table,
//! implements [`model::FmuModel`] and invokes [`export_fmi2!`] once.
//!
//! - [`variables`]: a model's variable table as data (units, ranges, enumerations).
//! - [`description`]: `modelDescription.xml`, GUID, documentation, generated from the table.
//! - [`model`]: the [`model::FmuModel`] interface and the checks every variable gets.
//! - [`instance`]: one instance: state machine, logging (safe Rust).
//! - [`snapshot`]: the serialised FMU state format.
//! - [`abi`]: the 34 FMI 2.0 C functions, each guarded, and the macro that exports them.
//! - [`abi3`]: every FMI 3.0 C function on the same instances, and [`export_fmi3!`].
//! - [`package`]: zipping a `.fmu`.
//! - [`unload`]: the tables and descriptions built once, freed when the host unloads the library.
//! - `host` (feature `host`, for tests and benchmarks): a minimal Rust host that loads a built
//!   FMU library through its C ABI.

pub mod abi;
pub mod abi3;
pub mod description;
#[cfg(feature = "host")]
pub mod host;
pub mod instance;
pub mod model;
pub mod package;
pub mod snapshot;
pub mod unload;
pub mod variables;
