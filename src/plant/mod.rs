//! Plants: what the controller flies. One interface, several fidelities.
//!
//! - [`analytic::PaperPlant`]: the model of Sec. III, eqs (3)-(5) with `Ṙ = R S(ω_Q)`.
//! - `mujoco_plant::MujocoPlant` (cargo feature `mujoco`): MuJoCo 3.17: rigid quadrotor with
//!   rotors, a tendon cable, the load.
//! - [`rigid::RigidPlant`]: the same physics as MuJoCo's, written independently (the
//!   cross-check; it builds and runs without MuJoCo).
//!
//! Every plant steps at its own fixed [`Plant::timestep`]; the runner decides how many steps
//! make a control period.

pub mod analytic;
pub mod config;
#[cfg(feature = "mujoco")]
pub mod mujoco;
pub mod rigid;

use analytic::PaperPlant;
use config::{InitialConfig, PlantConfig, PlantKind};
use controller::state::{StateReader, StateWriter};
use controller::{Command, Measurement};
pub use mujoco_plant::{ExternalForces, StepReport};
use rigid::RigidPlant;

/// Why a plant could not be built or restored.
#[derive(Debug, thiserror::Error)]
pub enum PlantError {
    /// A physics step outside `[1e-6, 1]` s.
    #[error("{0}")]
    Timestep(String),
    /// `mujoco` asked of a qsls built without the `mujoco` feature.
    #[error(
        "plant 'mujoco': this qsls was built without MuJoCo (cargo feature `mujoco`); \
         rebuild with the default features, or fly --plant rigid"
    )]
    MujocoNotBuilt,
    /// The plant refused its parameters (MuJoCo could not load or compile its model, ...).
    #[error("{0}")]
    Build(String),
    /// A saved state that does not fit this plant (another kind, version, truncated).
    #[error("{0}")]
    State(String),
}

/// A simulated quadrotor with a slung load.
pub trait Plant {
    /// The true state, as a measurement in the paper's frame.
    fn measurement(&self) -> Measurement;
    /// Advance by one [`Plant::timestep`], holding the command and the external forces.
    /// The report's tension is the cable's during the step [N] (negative: the taut analytic
    /// model needed a push).
    fn step(&mut self, command: &Command, forces: &ExternalForces) -> StepReport;
    /// The plant's step [s].
    fn timestep(&self) -> f64;
    /// Simulation time [s].
    fn time(&self) -> f64;
    /// `analytic`, `rigid`, `mujoco`.
    fn name(&self) -> &'static str;
}

/// Any of the plants, built from its configuration: what `qsls run --plant` flies and what the
/// plant FMU holds (the same code). Cloneable, and its evolving state can be saved as bytes.
#[derive(Clone)]
pub enum AnyPlant {
    Analytic(PaperPlant),
    Rigid(RigidPlant),
    #[cfg(feature = "mujoco")]
    Mujoco(mujoco_plant::MujocoPlant),
}

/// Format of [`AnyPlant::save_state`]. 2: the MuJoCo plant's state also holds its velocity lead
/// and the previous step's external forces.
const STATE_VERSION: u32 = 2;

impl AnyPlant {
    /// The plant `cfg.kind` with the true parameters of `cfg`, stepping by `dt` [s], at the
    /// initial state `initial` (rigid plants: rotors at hover thrust).
    pub fn build(cfg: &PlantConfig, initial: &InitialConfig, dt: f64) -> Result<Self, PlantError> {
        mujoco_plant::VehicleParams::check_timestep(dt).map_err(PlantError::Timestep)?;
        Ok(match cfg.kind {
            PlantKind::Analytic => {
                AnyPlant::Analytic(PaperPlant::new(cfg.model, &initial.state(), dt))
            }
            #[cfg(feature = "mujoco")]
            PlantKind::Mujoco => AnyPlant::Mujoco(
                mujoco_plant::MujocoPlant::new(
                    cfg.vehicle(),
                    cfg.rate_loop,
                    dt,
                    &cfg.rigid_initial_state(initial),
                )
                .map_err(PlantError::Build)?,
            ),
            #[cfg(not(feature = "mujoco"))]
            PlantKind::Mujoco => return Err(PlantError::MujocoNotBuilt),
            PlantKind::Rigid => AnyPlant::Rigid(
                RigidPlant::new(
                    cfg.vehicle(),
                    cfg.rate_loop,
                    dt,
                    &cfg.rigid_initial_state(initial),
                )
                .map_err(PlantError::Build)?,
            ),
        })
    }

    fn plant(&self) -> &dyn Plant {
        match self {
            AnyPlant::Analytic(p) => p,
            AnyPlant::Rigid(p) => p,
            #[cfg(feature = "mujoco")]
            AnyPlant::Mujoco(p) => p,
        }
    }

    fn plant_mut(&mut self) -> &mut dyn Plant {
        match self {
            AnyPlant::Analytic(p) => p,
            AnyPlant::Rigid(p) => p,
            #[cfg(feature = "mujoco")]
            AnyPlant::Mujoco(p) => p,
        }
    }

    /// The evolving state as versioned bytes (not the parameters: restore into a plant built
    /// from the same configuration).
    pub fn save_state(&self) -> Vec<u8> {
        let mut w = StateWriter::new(self.name(), STATE_VERSION);
        match self {
            AnyPlant::Analytic(p) => p.save_state(&mut w),
            AnyPlant::Rigid(p) => p.save_state(&mut w),
            #[cfg(feature = "mujoco")]
            AnyPlant::Mujoco(p) => p.save_state(&mut w),
        }
        w.finish()
    }

    /// Restore what [`AnyPlant::save_state`] wrote; an error (another plant kind, another
    /// version, truncated) leaves the plant as it was.
    pub fn restore_state(&mut self, bytes: &[u8]) -> Result<(), PlantError> {
        let mut next = self.clone();
        let restored = (|| {
            let mut r = StateReader::new(bytes, self.name(), STATE_VERSION)?;
            match &mut next {
                AnyPlant::Analytic(p) => p.restore_state(&mut r)?,
                AnyPlant::Rigid(p) => p.restore_state(&mut r)?,
                #[cfg(feature = "mujoco")]
                AnyPlant::Mujoco(p) => p.restore_state(&mut r)?,
            }
            r.finish()
        })();
        restored.map_err(PlantError::State)?;
        *self = next;
        Ok(())
    }
}

impl Plant for AnyPlant {
    fn measurement(&self) -> Measurement {
        self.plant().measurement()
    }
    fn step(&mut self, command: &Command, forces: &ExternalForces) -> StepReport {
        self.plant_mut().step(command, forces)
    }
    fn timestep(&self) -> f64 {
        self.plant().timestep()
    }
    fn time(&self) -> f64 {
        self.plant().time()
    }
    fn name(&self) -> &'static str {
        self.plant().name()
    }
}
