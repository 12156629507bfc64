//! What a plant is built from: which plant ([`PlantKind`]), its **true** parameters
//! ([`PlantConfig`]) and the initial state ([`InitialConfig`]). A scenario composes them
//! (`crate::scenario::Scenario::plant`, `::initial`); the plant FMU sets them from its
//! variables.

use crate::plant::analytic::InitialState;
use controller::Choice;
use controller::ModelParams;
use controller::fields::Bound;
use controller::math::exp_so3;
use mujoco_plant::{Airframe, MujocoOptions, RateLoopParams, RigidState, VehicleParams};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Which plant flies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum PlantKind {
    /// The paper's model of Sec. III (eqs 3-5).
    #[default]
    Analytic,
    /// MuJoCo 3.17: rigid quadrotor, rotors with lag and limits, tendon cable, load.
    Mujoco,
    /// The same physics as `mujoco`, written independently in Rust (the cross-check).
    Rigid,
}

impl Choice for PlantKind {
    const WHAT: &'static str = "plant";
    const ALL: &'static [Self] = &[PlantKind::Analytic, PlantKind::Mujoco, PlantKind::Rigid];
    fn name(self) -> &'static str {
        match self {
            PlantKind::Analytic => "analytic",
            PlantKind::Mujoco => "mujoco",
            PlantKind::Rigid => "rigid",
        }
    }
    fn help(self) -> &'static str {
        match self {
            PlantKind::Analytic => "the paper's model of Sec. III (eqs 3-5)",
            PlantKind::Mujoco => {
                "MuJoCo 3.17: rigid quadrotor, rotors, tendon cable that can go slack, load"
            }
            PlantKind::Rigid => "the same physics as mujoco, written independently in Rust",
        }
    }
}
controller::choice_conversions!(PlantKind);

/// The plant and its **true** parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct PlantConfig {
    pub kind: PlantKind,
    /// Masses, cable length, gravity (all plants).
    pub model: ModelParams,
    /// Inertia, rotors, motor lag, tether offset, cable stiffness (rigid plants).
    pub airframe: Airframe,
    /// The flight controller's body-rate loop (rigid plants).
    pub rate_loop: RateLoopParams,
    /// MuJoCo's integrator and options (the MuJoCo plant).
    pub mujoco: MujocoOptions,
}

impl PlantConfig {
    /// The true masses, airframe and rate loop within their ranges; the error names the field
    /// by its path in a scenario (`plant.model: ...`, `plant.airframe...`).
    pub fn validate(&self) -> Result<(), String> {
        self.model
            .validate()
            .map_err(|e| format!("plant.model: {e}"))?;
        self.airframe.validate().map_err(|e| format!("plant.{e}"))?;
        self.rate_loop.validate().map_err(|e| format!("plant.{e}"))
    }

    pub fn vehicle(&self) -> VehicleParams {
        VehicleParams {
            model: self.model,
            airframe: self.airframe,
            mujoco: self.mujoco,
        }
    }

    /// The initial state of a rigid plant: `initial`, rotors at hover thrust.
    pub fn rigid_initial_state(&self, initial: &InitialConfig) -> RigidState {
        let i = initial.state();
        let v = self.vehicle();
        RigidState::hanging(
            i.load_position,
            i.load_velocity,
            i.cable_direction,
            i.cable_rate,
            i.attitude,
            v.model.ell,
            &Vector3::from(v.airframe.tether_offset),
            v.hover_rotor_thrust(),
        )
    }
}

/// Initial state; defaults are the paper's (Sec. VI).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialConfig {
    /// `p_L(0)` [m]. Default [0.5, 0, -1].
    pub load_position: [f64; 3],
    /// `v_L(0)` [m/s]. Default 0.
    pub load_velocity: [f64; 3],
    /// `n(0)`. Default [0, 0, -1] (quadrotor straight above).
    pub cable_direction: [f64; 3],
    /// `ω(0)` [rad/s]. Default 0.
    pub cable_rate: [f64; 3],
    /// Initial yaw [rad] (`R(0)` a rotation about `e3`). Default 0.
    pub yaw: f64,
}

impl Default for InitialConfig {
    fn default() -> Self {
        InitialConfig {
            load_position: [0.5, 0.0, -1.0],
            load_velocity: [0.0; 3],
            cable_direction: [0.0, 0.0, -1.0],
            cable_rate: [0.0; 3],
            yaw: 0.0,
        }
    }
}

impl InitialConfig {
    /// Each component of `load_position` [m]: within 10 km of the origin.
    pub const POSITION: Bound = Bound::symmetric(1e4);
    /// Each component of `load_velocity` [m/s].
    pub const VELOCITY: Bound = Bound::symmetric(100.0);
    /// Each component of `cable_direction` (normalised on use; its norm must exceed
    /// [`InitialConfig::DIRECTION_MIN_NORM`]).
    pub const DIRECTION: Bound = Bound::symmetric(1e3);
    pub const DIRECTION_MIN_NORM: f64 = 1e-6;
    /// Each component of `cable_rate` [rad/s].
    pub const CABLE_RATE: Bound = Bound::symmetric(1e3);
    /// `yaw` [rad].
    pub const YAW: Bound = Bound::symmetric(1e3);

    /// An error naming the first component outside its range (`initial.load_position[0] = 1e308
    /// is outside its admissible range [-10000, 10000] m`), or a cable direction too short to
    /// normalise.
    pub fn validate(&self) -> Result<(), String> {
        for (name, unit, bound, v) in [
            ("load_position", "m", Self::POSITION, &self.load_position),
            ("load_velocity", "m/s", Self::VELOCITY, &self.load_velocity),
            (
                "cable_direction",
                "",
                Self::DIRECTION,
                &self.cable_direction,
            ),
            ("cable_rate", "rad/s", Self::CABLE_RATE, &self.cable_rate),
        ] {
            for (k, x) in v.iter().enumerate() {
                bound.check(&format!("initial.{name}[{k}]"), unit, *x)?;
            }
        }
        Self::YAW.check("initial.yaw", "rad", self.yaw)?;
        let norm = Vector3::from(self.cable_direction).norm();
        if !(norm > Self::DIRECTION_MIN_NORM) {
            return Err(format!(
                "initial.cable_direction must be a non-zero vector (norm above {:e}), got {:?}",
                Self::DIRECTION_MIN_NORM,
                self.cable_direction
            ));
        }
        Ok(())
    }

    pub fn state(&self) -> InitialState {
        InitialState {
            load_position: self.load_position.into(),
            load_velocity: self.load_velocity.into(),
            cable_direction: self.cable_direction.into(),
            cable_rate: self.cable_rate.into(),
            attitude: exp_so3(&Vector3::new(0.0, 0.0, self.yaw)),
        }
    }
}
