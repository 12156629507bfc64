//! The qsls plants as one FMI 2.0 Co-Simulation FMU (`QslsPlant.fmu`): the analytic, rigid and
//! MuJoCo plants that `qsls run --plant` flies, the same code, chosen by `plant.kind`. The FMI
//! plumbing is the shared `qsls-fmi` crate; this crate is the plant's model.
//!
//! - [`variables`]: the variable table (the controller FMU's names, the plant's parameters).
//! - [`description`]: `modelDescription.xml`, GUID, documentation.
//! - [`model`]: the plant stepped on its own grid inside `fmi2DoStep`.

pub mod description;
pub mod model;
pub mod variables;

// The FMI 2.0 functions; the FMI 3.0 library (`plant_fmu3/`) links this crate without them.
#[cfg(feature = "fmi2")]
qsls_fmi::export_fmi2!(crate::model::PlantModel);
