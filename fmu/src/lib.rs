//! The UDE controller as an FMI 2.0 Co-Simulation FMU. The FMI plumbing (C ABI, state machine,
//! snapshots, XML) is the shared `qsls-fmi` crate; this crate is the controller's model.
//!
//! - [`variables`]: the controller FMU's variable table (value references, units, bindings).
//! - [`description`]: its `modelDescription.xml`, GUID, documentation.
//! - [`model`]: the model: variables to and from the controller; sampling inside `doStep`.

pub mod description;
pub mod model;
pub mod variables;

// The FMI 2.0 functions; the FMI 3.0 library (`fmu3/`) links this crate without them.
#[cfg(feature = "fmi2")]
qsls_fmi::export_fmi2!(crate::model::Model);
