//! The controller FMU as FMI 3.0 Co-Simulation: the same model, variable table and state machine
//! as the FMI 2.0 FMU (`fmu/`), through the FMI 3.0 C ABI of `qsls-fmi` (`abi3.rs`).
//! `make fmu` packs it as `QslsUdeController-fmi3.fmu` (docs/fmu.md).

qsls_fmi::export_fmi3!(qsls_fmu::model::Model);
