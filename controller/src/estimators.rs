//! Online estimates of the load's parameters from the measurements (docs/control-law.md §9).
//!
//! - [`CableLengthEstimate`]: the cable length `ℓ` from the measured positions,
//!   `d = ‖p_Q - p_L‖`, filtered with a bounded step, used wherever the law uses `ℓ` once it has
//!   seen enough plausible samples; the told `ℓ` is the start and the fallback.

use crate::types::Measurement;

/// Time constant `τ_ℓ` of the cable-length filter [s].
pub const ELL_TIME_CONSTANT_S: f64 = 0.5;
/// Largest innovation `|d - ℓ̂|` one sample may feed the filter [m]: an outlier moves `ℓ̂` by at
/// most `(1 - e^{-h/τ_ℓ}) · 0.01` m, and `ℓ̂` moves at most about `0.01/τ_ℓ` = 2 cm/s.
pub const ELL_STEP_M: f64 = 0.01;
/// A sample is plausible when the cable neither lengthens nor shortens faster than this [m/s]
/// (`|nᵀ(v_Q - v_L)|`: a taut cable's length does not change; a slack one's does).
pub const ELL_RATE_GATE_M_S: f64 = 0.1;
/// ... and when `d` is within this factor of the told `ℓ` (a lost marker, a swapped body).
pub const ELL_RATIO_GATE: f64 = 1.5;
/// Plausible samples needed before the measured `ℓ̂` is used [s].
pub const ELL_WARMUP_S: f64 = 0.2;
/// Without a plausible sample for this long the law falls back to the told `ℓ` [s].
pub const ELL_STALE_S: f64 = 1.0;

/// The cable length measured from the two positions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CableLengthEstimate {
    /// `ℓ̂` [m].
    pub ell: f64,
    /// Time of the last sample [s].
    pub t: f64,
    /// Time of the last plausible sample [s].
    pub last_plausible_t: f64,
    /// Time fed by plausible samples since the estimate started [s].
    pub plausible_s: f64,
}

impl CableLengthEstimate {
    /// The estimate at its start (time `t`): the told length, nothing measured yet.
    pub fn start(t: f64, told: f64) -> Self {
        CableLengthEstimate {
            ell: told,
            t,
            last_plausible_t: f64::NEG_INFINITY,
            plausible_s: 0.0,
        }
    }

    /// Whether the measurement `m` is a plausible sample of the cable's length: finite, within
    /// [`ELL_RATIO_GATE`] of the told length, not lengthening or shortening (taut).
    pub fn plausible(m: &Measurement, told: f64) -> bool {
        let d = m.quad_position - m.load_position;
        let len = d.norm();
        if !(len.is_finite() && len > told / ELL_RATIO_GATE && len < told * ELL_RATIO_GATE) {
            return false;
        }
        let rate = (d / len).dot(&(m.quad_velocity - m.load_velocity));
        rate.abs() <= ELL_RATE_GATE_M_S
    }

    /// The estimate at time `t` with the new measurement `m`:
    /// `ℓ̂⁺ = ℓ̂ + (1 - e^{-h/τ_ℓ}) clamp(d - ℓ̂, ±ELL_STEP_M)` on a plausible sample, `ℓ̂` held
    /// otherwise.
    pub fn advance(&self, t: f64, m: &Measurement, told: f64) -> Self {
        let h = (t - self.t).max(0.0);
        let mut next = CableLengthEstimate { t, ..*self };
        if Self::plausible(m, told) {
            let d = (m.quad_position - m.load_position).norm();
            let alpha = -(-h / ELL_TIME_CONSTANT_S).exp_m1();
            next.ell += alpha * (d - self.ell).clamp(-ELL_STEP_M, ELL_STEP_M);
            next.last_plausible_t = t;
            next.plausible_s += h;
        }
        next
    }

    /// The length the law uses at `t`: `ℓ̂` once warmed up and while fresh, else `told`; and
    /// whether it is the measured one.
    pub fn in_use(&self, told: f64) -> (f64, bool) {
        let fresh = self.t - self.last_plausible_t <= ELL_STALE_S;
        if self.plausible_s >= ELL_WARMUP_S && fresh {
            (self.ell, true)
        } else {
            (told, false)
        }
    }
}
