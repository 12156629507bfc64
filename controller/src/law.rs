//! Which control law flies, and with what: [`LawSpec`], the one list of laws.
//!
//! A scenario's `controller` section, the CLI's `--controller`, `qsls validate --compare`'s
//! baselines and the FMU's `controller.law` enumeration all read [`LawKind::ALL`]. To add a law:
//! a variant here, its entry in `ALL`, its name and help, and its arm in [`LawSpec::build`]; the
//! compiler points at nothing else, and `tests/every_law.rs` checks that the CLI, the FMU and
//! `validate --compare` fly it.

use crate::choice::Choice;
use crate::choice_conversions;
use crate::fields::Bound;
use crate::geometric::{GeometricController, GeometricGains, GeometricParams};
use crate::params::{DerivativeModel, Gains, LawOptions, ModelParams, UdeParams};
use crate::types::Controller;
use crate::ude::UdeController;
use serde::{Deserialize, Serialize};

/// The law (and, for the UDE law's variants, what is changed in it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum LawKind {
    /// The UDE-based law of Sec. IV (docs/control-law.md), derivatives along the model that
    /// `options.derivatives` names (default the disturbance-aware one).
    #[default]
    Ude,
    /// The UDE law with derivatives along the disturbance-free model.
    UdeDisturbanceFree,
    /// The same backstepping law without any UDE (`k_L = k_C = k_X = k_Y = 0`).
    Nominal,
    /// The UDE law with `Ḟ_xd`, `ω̇_d`, `ṙ_d` numerically differentiated, as [29] does
    /// (backward differences low-passed at `options.numdiff_cutoff_hz`).
    UdeNumdiff,
    /// The UDE law with the paper's printed derivative definition (unstable).
    UdePaper,
    /// The geometric controller of Sreenath, Lee and Kumar (CDC 2013), gains in `geometric`.
    Geometric,
}

impl Choice for LawKind {
    const WHAT: &'static str = "controller";
    /// The order of the FMU's `controller.law` values and of `validate --compare`'s columns.
    const ALL: &'static [Self] = &[
        LawKind::Ude,
        LawKind::UdeDisturbanceFree,
        LawKind::Nominal,
        LawKind::UdeNumdiff,
        LawKind::UdePaper,
        LawKind::Geometric,
    ];
    fn name(self) -> &'static str {
        match self {
            LawKind::Ude => "ude",
            LawKind::UdeDisturbanceFree => "ude-disturbance-free",
            LawKind::Nominal => "nominal",
            LawKind::UdeNumdiff => "ude-numdiff",
            LawKind::UdePaper => "ude-paper",
            LawKind::Geometric => "geometric",
        }
    }
    fn help(self) -> &'static str {
        match self {
            LawKind::Ude => {
                "the UDE law of Sec. IV, derivatives along options.derivatives (default disturbance-aware)"
            }
            LawKind::UdeDisturbanceFree => {
                "the UDE law, derivatives along the disturbance-free model"
            }
            LawKind::Nominal => {
                "the same backstepping law without any UDE (k_L = k_C = k_X = k_Y = 0)"
            }
            LawKind::UdeNumdiff => {
                "the UDE law with numerically differentiated F_xd, omega_d, r_d, as [29] does"
            }
            LawKind::UdePaper => {
                "the UDE law with the paper's printed derivative definition (unstable)"
            }
            LawKind::Geometric => {
                "the geometric controller of Sreenath, Lee and Kumar, CDC 2013 (geometric.*)"
            }
        }
    }
}
choice_conversions!(LawKind);

impl LawKind {
    /// The baselines `validate --compare` flies beside the UDE law: every other law.
    pub fn baselines() -> impl Iterator<Item = LawKind> {
        LawKind::ALL.iter().copied().filter(|&k| k != LawKind::Ude)
    }
}

/// A law and everything it is configured with: a scenario's `controller` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct LawSpec {
    pub kind: LawKind,
    /// Masses, cable length and `g` the controller is told (may differ from the plant's).
    pub model: ModelParams,
    /// The UDE law's gains (the `geometric` law has its own).
    pub gains: Gains,
    pub options: LawOptions,
    /// Gains of the `geometric` baseline.
    pub geometric: GeometricGains,
    /// `ψ_d` [rad].
    pub yaw_d: f64,
}

impl LawSpec {
    /// The spec of `kind` with every other value at its default.
    pub fn of(kind: LawKind) -> Self {
        LawSpec {
            kind,
            ..LawSpec::default()
        }
    }

    /// The UDE law's parameters, with what the kind changes applied.
    pub fn ude_params(&self) -> UdeParams {
        let mut p = UdeParams {
            model: self.model,
            gains: self.gains,
            options: self.options,
            yaw_d: self.yaw_d,
        };
        match self.kind {
            LawKind::Ude | LawKind::Geometric => {}
            LawKind::UdeDisturbanceFree => p.options.derivatives = DerivativeModel::DisturbanceFree,
            LawKind::Nominal => {
                let g = &mut p.gains;
                (g.k_l, g.k_c, g.k_x, g.k_y) = (0.0, 0.0, 0.0, 0.0)
            }
            LawKind::UdePaper => p.options.derivatives = DerivativeModel::PaperNominal,
            LawKind::UdeNumdiff => p.options.derivatives = DerivativeModel::Numerical,
        }
        p
    }

    /// The geometric baseline's parameters.
    pub fn geometric_params(&self) -> GeometricParams {
        GeometricParams {
            model: self.model,
            gains: self.geometric,
            yaw_d: self.yaw_d,
        }
    }

    /// An error naming the first value out of range (`model: m_q = ...`, `gains: ...`).
    pub fn validate(&self) -> Result<(), String> {
        self.model.validate().map_err(|e| format!("model: {e}"))?;
        self.gains.validate().map_err(|e| format!("gains: {e}"))?;
        self.options
            .validate()
            .map_err(|e| format!("options: {e}"))?;
        self.geometric_params()
            .validate()
            .map_err(|e| format!("geometric: {e}"))?;
        Bound::FINITE.check("yaw_d", "rad", self.yaw_d)
    }

    /// The controller, with no state.
    pub fn build(&self) -> Box<dyn Controller> {
        match self.kind {
            LawKind::Geometric => Box::new(GeometricController::new(self.geometric_params())),
            LawKind::Ude
            | LawKind::UdeDisturbanceFree
            | LawKind::Nominal
            | LawKind::UdeNumdiff
            | LawKind::UdePaper => Box::new(UdeController::new(self.ude_params())),
        }
    }
}
