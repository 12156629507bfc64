//! Online estimates of the load's parameters from the measurements (docs/control-law.md §9,
//! §10).
//!
//! - [`CableLengthEstimate`]: the cable length `ℓ` from the measured positions,
//!   `d = ‖p_Q - p_L‖`, filtered with a bounded step, used wherever the law uses `ℓ` once it has
//!   seen enough plausible samples; the told `ℓ` is the start and the fallback.
//! - [`LoadMassEstimate`]: the load mass from the momentum balance of both bodies over each
//!   control period, the delivered thrust and the measured velocities.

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

    /// The measured length `d = ‖p_Q - p_L‖` [m] where the measurement `m` is a plausible
    /// sample of the cable's length: finite, within [`ELL_RATIO_GATE`] of the told length, not
    /// lengthening or shortening (taut); `None` otherwise.
    pub fn plausible_length(m: &Measurement, told: f64) -> Option<f64> {
        let d = m.quad_position - m.load_position;
        let len = d.norm();
        if !(len.is_finite() && len > told / ELL_RATIO_GATE && len < told * ELL_RATIO_GATE) {
            return None;
        }
        let rate = (d / len).dot(&(m.quad_velocity - m.load_velocity));
        (rate.abs() <= ELL_RATE_GATE_M_S).then_some(len)
    }

    /// The estimate at time `t` with the new measurement `m`:
    /// `ℓ̂⁺ = ℓ̂ + (1 - e^{-h/τ_ℓ}) clamp(d - ℓ̂, ±ELL_STEP_M)` on a plausible sample, `ℓ̂` held
    /// otherwise.
    pub fn advance(&self, t: f64, m: &Measurement, told: f64) -> Self {
        let h = (t - self.t).max(0.0);
        let mut next = CableLengthEstimate { t, ..*self };
        if let Some(d) = Self::plausible_length(m, told) {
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

/// Bandwidth `λ` of the regression filter `H(s) = λ/(s + λ)` of the load-mass estimate [1/s].
pub const MASS_FILTER_RAD_S: f64 = 5.0;
/// Bandwidth `μ` of the slow mean that is taken out of both sides of the regression [1/s]: a
/// steady force (wind, a standing push, gravity's share) has no variation and drops out.
pub const MASS_MEAN_RAD_S: f64 = 0.5;
/// Adaptation gain `γ` of the normalised gradient [1/s]: 0.25 takes a 40 % error under 5 % within
/// 20 s on the paper's Lissajous, and keeps the wander under the Sec. VI disturbance to a few %.
pub const MASS_GAIN: f64 = 0.25;
/// Excitation scale `ε` [(m/s²)²]: below `|ψ̃|² ≈ ε` the reference's acceleration varies too
/// little to tell the load's mass, and the estimate holds (its rate falls as `|ψ̃|²/ε`).
pub const MASS_EXCITATION: f64 = 0.04;
/// Largest rate of the estimate [kg/s].
pub const MASS_RATE_KG_S: f64 = 0.05;
/// The estimate stays within `[told/r, told·r]` (projection).
pub const MASS_RATIO_BOUND: f64 = 5.0;
/// For this long after the start only the filters run [s]: they must forget their start (the
/// slow means start after it).
pub const MASS_WARMUP_S: f64 = 5.0 / MASS_FILTER_RAD_S;

/// How the law's velocities are measured, for the load-mass estimate: the true velocities, or
/// a motion-capture loop's (positions differenced over one sample, then a first-order low-pass
/// of cut-off `cutoff_hz`, `v̂ ← v̂ + α (Δp/Δt - v̂)`, `α = 1 - e^{-2π f_c Δt}`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VelocitySource {
    True,
    Differenced { cutoff_hz: f64 },
}

/// The load mass estimated online from the measured motion and the delivered thrust
/// (docs/control-law.md §10).
///
/// Over each control period `[t - h, t]` the momentum of both bodies changes by what the thrust
/// and the external forces give it (the cable's tension is internal):
/// `m_Q Δv_Q + m_L Δv_L - (m_Q + m_L) g e3 h = -∫T r dt + ∫d dt`. Divided by `h`, it is a
/// regression `z = m_L φ + d̄`, `z = F̄ - m_Q (Δv_Q/h - g e3)`, `φ = Δv_L/h - g e3`, with `F̄` the
/// period's mean thrust force: the commanded thrust through the declared motor lag `τ_a`,
/// averaged exactly over the period, along the mean of the measured thrust axes. Where the
/// velocities come from a motion-capture loop, `F̄` passes through the same two-sample mean and
/// low-pass as they do, so both sides stay one motion. Both sides then pass through
/// `H(s) = λ/(s + λ)` and lose their slow mean (bandwidth `μ`): `z̃ = m_L φ̃ + d̃`, `d̃ ≈ 0` for a
/// steady `d`. The estimate follows a normalised gradient with the reference's acceleration as
/// instrument, `ψ = p̈_d - g e3` filtered the same way:
/// `ṁ = γ ψ̃ᵀ(z̃ - m̂ φ̃)/(ε + |ψ̃|²)`, rate-bounded and projected onto the bounds. The
/// instrument is free of the measurement noise that `φ̃` carries twice differentiated (with `φ̃`
/// itself the noise biases `m̂` toward 0), and it is zero when the reference does not move: in a
/// hover the estimate holds whatever the disturbances do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadMassEstimate {
    /// `m̂_L` [kg].
    pub m_l: f64,
    /// Time of the last update [s].
    pub t: f64,
    /// The thrust commanded over the period that ends now [N], and the thrust the motors
    /// deliver at `t` [N].
    pub thrust_commanded: f64,
    pub thrust_delivered: f64,
    /// The measured load and quadrotor velocities [m/s] and thrust axis `r` at `t`.
    pub v_l: nalgebra::Vector3<f64>,
    pub v_q: nalgebra::Vector3<f64>,
    pub r: nalgebra::Vector3<f64>,
    /// The previous period's mean thrust force [N], and the force as the velocity filter has it
    /// [N] (motion capture only).
    pub force_previous: nalgebra::Vector3<f64>,
    pub force_filtered: nalgebra::Vector3<f64>,
    /// `H[z]` [N], `H[φ]`, `H[ψ]` [m/s²], and their slow means.
    pub z_f: nalgebra::Vector3<f64>,
    pub phi_f: nalgebra::Vector3<f64>,
    pub psi_f: nalgebra::Vector3<f64>,
    pub z_mean: nalgebra::Vector3<f64>,
    pub phi_mean: nalgebra::Vector3<f64>,
    pub psi_mean: nalgebra::Vector3<f64>,
    /// `|ψ̃|²` at the last update [(m/s²)²] (how much the reference excites the estimate).
    pub excitation: f64,
    /// Time left of the warm-up [s].
    pub warmup_s: f64,
}

impl LoadMassEstimate {
    /// Numbers in [`LoadMassEstimate::to_vector`].
    pub const LEN: usize = 38;

    /// The estimate started at `t` from the told mass `told` with the measurement `m` and the
    /// thrust `thrust` [N] commanded at `t`.
    pub fn start(t: f64, told: f64, m: &Measurement, thrust: f64) -> Self {
        let zero = nalgebra::Vector3::zeros();
        let r = m.attitude * crate::math::e3();
        LoadMassEstimate {
            m_l: told,
            t,
            thrust_commanded: thrust,
            thrust_delivered: thrust,
            v_l: m.load_velocity,
            v_q: m.quad_velocity,
            r,
            force_previous: -r * thrust,
            force_filtered: -r * thrust,
            z_f: zero,
            phi_f: zero,
            psi_f: zero,
            z_mean: zero,
            phi_mean: zero,
            psi_mean: zero,
            excitation: 0.0,
            warmup_s: MASS_WARMUP_S,
        }
    }

    /// The estimate at `t` with the measurement `m`, the reference's acceleration `p̈_d` [m/s²],
    /// the believed `g`, `m_Q`, the told `m_L` (for the bounds), the declared motor lag `tau_a`
    /// [s] and velocity source; the thrust commanded at `t` is set afterwards with
    /// [`LoadMassEstimate::hold_thrust`].
    #[allow(clippy::too_many_arguments)]
    pub fn advance(
        &self,
        t: f64,
        m: &Measurement,
        reference_acceleration: &nalgebra::Vector3<f64>,
        (g, m_q, told): (f64, f64, f64),
        tau_a: f64,
        velocities: VelocitySource,
    ) -> Self {
        let h = t - self.t;
        if !(h > 0.0) {
            return *self;
        }
        let mut e = *self;
        e.t = t;
        // the motors over the period: ḟ = (T_c - f)/τ_a with T_c held; its exact mean
        let (tc, f0) = (self.thrust_commanded, self.thrust_delivered);
        let (decay, mean_weight) = if tau_a > 0.0 {
            let d = (-h / tau_a).exp();
            (d, -(-h / tau_a).exp_m1() * tau_a / h)
        } else {
            (0.0, 0.0)
        };
        e.thrust_delivered = tc + (f0 - tc) * decay;
        let thrust_mean = tc + (f0 - tc) * mean_weight;
        e.r = m.attitude * crate::math::e3();
        let force = -(self.r + e.r) * (thrust_mean / 2.0);
        // the force as the velocities see it
        let seen_force = match velocities {
            VelocitySource::True => force,
            VelocitySource::Differenced { cutoff_hz } => {
                let alpha = -(-2.0 * std::f64::consts::PI * cutoff_hz * h).exp_m1();
                let two_sample = (force + self.force_previous) / 2.0;
                self.force_filtered + (two_sample - self.force_filtered) * alpha
            }
        };
        e.force_previous = force;
        e.force_filtered = seen_force;
        (e.v_l, e.v_q) = (m.load_velocity, m.quad_velocity);
        let ge3 = crate::math::e3() * g;
        let z = seen_force - ((m.quad_velocity - self.v_q) / h - ge3) * m_q;
        let phi = (m.load_velocity - self.v_l) / h - ge3;
        let psi = reference_acceleration - ge3;
        // H (started at the first period's values), then the slow means out
        if self.warmup_s >= MASS_WARMUP_S {
            (e.z_f, e.phi_f, e.psi_f) = (z, phi, psi);
        }
        let a = -(-MASS_FILTER_RAD_S * h).exp_m1();
        e.z_f += (z - e.z_f) * a;
        e.phi_f += (phi - e.phi_f) * a;
        e.psi_f += (psi - e.psi_f) * a;
        if self.warmup_s > 0.0 {
            (e.z_mean, e.phi_mean, e.psi_mean) = (e.z_f, e.phi_f, e.psi_f);
            e.warmup_s = (self.warmup_s - h).max(0.0);
            return e;
        }
        let b = -(-MASS_MEAN_RAD_S * h).exp_m1();
        e.z_mean += (e.z_f - self.z_mean) * b;
        e.phi_mean += (e.phi_f - self.phi_mean) * b;
        e.psi_mean += (e.psi_f - self.psi_mean) * b;
        let (z_t, phi_t) = (e.z_f - e.z_mean, e.phi_f - e.phi_mean);
        let psi_t = e.psi_f - e.psi_mean;
        e.excitation = psi_t.norm_squared();
        // normalised gradient with the reference as instrument, rate-bounded, projected
        let rate =
            MASS_GAIN * psi_t.dot(&(z_t - phi_t * self.m_l)) / (MASS_EXCITATION + e.excitation);
        let step = (rate * h).clamp(-MASS_RATE_KG_S * h, MASS_RATE_KG_S * h);
        e.m_l = (self.m_l + step).clamp(told / MASS_RATIO_BOUND, told * MASS_RATIO_BOUND);
        e
    }

    /// Record the thrust commanded at this update [N] (held until the next).
    pub fn hold_thrust(&mut self, thrust: f64) {
        self.thrust_commanded = thrust;
    }

    /// Every number but `t`, for saved states and linearisations.
    pub fn to_vector(&self) -> [f64; Self::LEN] {
        let mut x = [0.0; Self::LEN];
        x[..3].copy_from_slice(&[self.m_l, self.thrust_commanded, self.thrust_delivered]);
        let vs = [
            self.v_l,
            self.v_q,
            self.r,
            self.force_previous,
            self.force_filtered,
            self.z_f,
            self.phi_f,
            self.psi_f,
            self.z_mean,
            self.phi_mean,
            self.psi_mean,
        ];
        for (i, v) in vs.iter().enumerate() {
            x[3 + 3 * i..6 + 3 * i].copy_from_slice(v.as_slice());
        }
        x[36] = self.excitation;
        x[37] = self.warmup_s;
        x
    }

    /// The inverse of [`LoadMassEstimate::to_vector`], at time `t`.
    pub fn from_vector(t: f64, x: &[f64]) -> Self {
        let v = |i: usize| nalgebra::Vector3::new(x[3 + 3 * i], x[4 + 3 * i], x[5 + 3 * i]);
        LoadMassEstimate {
            m_l: x[0],
            t,
            thrust_commanded: x[1],
            thrust_delivered: x[2],
            v_l: v(0),
            v_q: v(1),
            r: v(2),
            force_previous: v(3),
            force_filtered: v(4),
            z_f: v(5),
            phi_f: v(6),
            psi_f: v(7),
            z_mean: v(8),
            phi_mean: v(9),
            psi_mean: v(10),
            excitation: x[36],
            warmup_s: x[37],
        }
    }
}
