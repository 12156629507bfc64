//! Parameters as data, with the paper's values (Sec. VI) as documented defaults.

use serde::{Deserialize, Serialize};

/// Physical parameters of the quadrotor-slung-load system. The controller holds the values it
/// **believes**; the plant holds the true ones; they may differ (that is what the UDEs absorb).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelParams {
    /// Quadrotor mass `m_Q` [kg]. Default 0.21 (Sec. VI).
    pub m_q: f64,
    /// Load mass `m_L` [kg]. Default 0.05 (Sec. VI).
    pub m_l: f64,
    /// Cable length `ℓ` [m]. Default 0.6 (Sec. VI).
    pub ell: f64,
    /// Gravitational acceleration `g` [m/s²], along `+e3` (down). Default 9.81.
    pub g: f64,
}

impl Default for ModelParams {
    fn default() -> Self {
        ModelParams {
            m_q: 0.21,
            m_l: 0.05,
            ell: 0.6,
            g: 9.81,
        }
    }
}

impl ModelParams {
    /// An error naming the first parameter that is not finite and positive.
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [
            ("m_q", self.m_q),
            ("m_l", self.m_l),
            ("ell", self.ell),
            ("g", self.g),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} must be finite and positive, got {v}"));
            }
        }
        Ok(())
    }
}

/// Control gains of eqs (13)-(21); defaults are the paper's (Sec. VI).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Gains {
    /// `k_p` [1/s], position error in the coupling error `e = k_p e_p + e_v`. Default 1.
    pub k_p: f64,
    /// `k_2` [1/s], coupling error damping in (13). Default 1.
    pub k_2: f64,
    /// `k_n` [1/s], cable direction error in `ω_d`. Default 2.
    pub k_n: f64,
    /// `k_ω` [1/s], cable rate error in `τ_x`. Default 2.
    pub k_omega: f64,
    /// `k_ψ` [1/s], yaw error in (21). Default 2.
    pub k_psi: f64,
    /// `k_ωQ` [1/s], thrust direction error in (21). Default 4.
    pub k_omega_q: f64,
    /// `k_L` [1/s], load UDE filter bandwidth `G_L(s) = k_L/(s + k_L)`. 0 turns the UDE off. Default 10.
    pub k_l: f64,
    /// `k_C` [1/s], cable UDE filter bandwidth `G_C(s) = k_C/(s + k_C)`. 0 turns the UDE off. Default 10.
    pub k_c: f64,
    /// `k_X` [1/s], bandwidth of the filter that gives the disturbance-aware derivative model its
    /// load constant `c_L` (design.md §9; used with `derivatives = disturbance-aware`). 0 makes
    /// that model the disturbance-free one. Default 10 (= `k_L`'s default).
    pub k_x: f64,
    /// `k_Y` [1/s], the same for the cable constant `c_C` (design.md §9). Default 10 (= `k_C`'s).
    pub k_y: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Gains {
            k_p: 1.0,
            k_2: 1.0,
            k_n: 2.0,
            k_omega: 2.0,
            k_psi: 2.0,
            k_omega_q: 4.0,
            k_l: 10.0,
            k_c: 10.0,
            k_x: 10.0,
            k_y: 10.0,
        }
    }
}

impl Gains {
    /// An error naming the first gain that is not finite and non-negative.
    pub fn validate(&self) -> Result<(), String> {
        let all = [
            ("k_p", self.k_p),
            ("k_2", self.k_2),
            ("k_n", self.k_n),
            ("k_omega", self.k_omega),
            ("k_psi", self.k_psi),
            ("k_omega_q", self.k_omega_q),
            ("k_l", self.k_l),
            ("k_c", self.k_c),
            ("k_x", self.k_x),
            ("k_y", self.k_y),
        ];
        for (name, v) in all {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!(
                    "gain {name} must be finite and non-negative, got {v}"
                ));
            }
        }
        Ok(())
    }
}

/// The coefficient of `n_d` in `W` (design.md §8).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum CableFeedforward {
    /// Coefficient 1, as the Lyapunov derivative (17) implies. Default.
    #[default]
    Unit,
    /// Coefficient `k_n`, as (20) prints (also Lyapunov-valid).
    KN,
}

/// Along which model the controller differentiates its own signals (design.md §8, §9).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum DerivativeModel {
    /// Exact derivatives along the closed-loop x-system (8) with the unknown part of the load and
    /// cable disturbances held at the constants `c_L`, `c_C` that two UDEs of their own estimate
    /// (bandwidths `k_X`, `k_Y`), UDE states propagated (design.md §9). Default: under a steady
    /// disturbance the estimates then equal it and `n = n_d`.
    #[default]
    DisturbanceAware,
    /// Exact derivatives along the disturbance-free closed-loop model (`c_L = c_C = 0`), UDE
    /// states propagated (design.md §8). Identical to `disturbance-aware` without disturbance.
    #[serde(alias = "closed-loop")]
    DisturbanceFree,
    /// The paper's definition: nominal part with estimation errors zero (`ė_v = -w`, `Δ̂`
    /// frozen). Unstable at the paper's gains; kept to show it.
    PaperNominal,
    /// `Ḟ_xd`, `ω̇_d`, `ṙ_d` by numerically differentiating the sampled signals, as the paper
    /// says [29] does: a backward difference per sample, low-passed at
    /// `LawOptions::numdiff_cutoff_hz`. The baseline `ude-numdiff`.
    Numerical,
}

impl DerivativeModel {
    /// Every model, in the order of the FMU's `options.derivatives` values.
    pub const ALL: [DerivativeModel; 4] = [
        DerivativeModel::DisturbanceAware,
        DerivativeModel::PaperNominal,
        DerivativeModel::Numerical,
        DerivativeModel::DisturbanceFree,
    ];
}

/// Variants of the law that the paper's text leaves open or prints differently.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LawOptions {
    pub cable_feedforward: CableFeedforward,
    pub derivatives: DerivativeModel,
    /// Cut-off of the first-order low-pass on each numerical derivative [Hz] (with
    /// `derivatives = numerical`). Default 5: with the differentiators started from their first samples, it flies `hover`,
    /// `sim-lissajous` and `sim-lissajous-nodist`, which 10 and 20 Hz do not (see the README).
    pub numdiff_cutoff_hz: f64,
}

impl Default for LawOptions {
    fn default() -> Self {
        LawOptions {
            cable_feedforward: CableFeedforward::Unit,
            derivatives: DerivativeModel::DisturbanceAware,
            numdiff_cutoff_hz: 5.0,
        }
    }
}

/// Everything the UDE controller is configured with.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct UdeParams {
    /// The masses, cable length and gravity the controller believes.
    pub model: ModelParams,
    pub gains: Gains,
    pub options: LawOptions,
    /// Desired yaw `ψ_d` [rad]. Default 0.
    pub yaw_d: f64,
}

impl UdeParams {
    pub fn validate(&self) -> Result<(), String> {
        self.model.validate()?;
        self.gains.validate()?;
        if !self.yaw_d.is_finite() {
            return Err(format!("yaw_d must be finite, got {}", self.yaw_d));
        }
        Ok(())
    }
}
