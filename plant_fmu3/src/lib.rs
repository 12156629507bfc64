//! The plant FMU as FMI 3.0 Co-Simulation: the same model, variable table and state machine as
//! the FMI 2.0 plant FMU (`plant_fmu/`), through the FMI 3.0 C ABI of `qsls-fmi` (`abi3.rs`).
//! `make fmu` packs it as `QslsPlant-fmi3.fmu`, MuJoCo beside it in `binaries/x86_64-linux/`.

qsls_fmi::export_fmi3!(qsls_plant_fmu::model::PlantModel);
