//! What the controller sees: the plant's state, or the motion-capture loop of the experiments
//! (Sec. VII: VICON at 100 Hz, sub-millimetre accuracy).
//!
//! With `motion_capture` on, positions get zero-mean Gaussian noise of `position_noise_m`
//! (per axis), the attitude a small random rotation of `attitude_noise_rad`, and velocities are
//! estimated from the noisy positions as motion-capture pipelines do: a backward difference over
//! one sample, low-passed by a first-order filter of cut-off `velocity_cutoff_hz`
//! (`v̂ ← v̂ + α (Δp/Δt − v̂)`, `α = 1 − e^{-2π f_c Δt}`). The true velocity seeds the filter.

use controller::Measurement;
use controller::field;
use controller::fields::{Bound, Field, check_fields};
use controller::math::exp_so3;
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// The measurement model. Default: off (the controller sees the true state).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensingConfig {
    /// Motion capture with noise and estimated velocities.
    pub motion_capture: bool,
    /// Position noise, standard deviation per axis [m]. Default 3e-4 (sub-millimetre).
    pub position_noise_m: f64,
    /// Attitude noise, standard deviation of the rotation angle per axis [rad]. Default 2e-3.
    pub attitude_noise_rad: f64,
    /// Cut-off of the velocity filter [Hz]. Default 15.
    pub velocity_cutoff_hz: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for SensingConfig {
    fn default() -> Self {
        SensingConfig {
            motion_capture: false,
            position_noise_m: 3e-4,
            attitude_noise_rad: 2e-3,
            velocity_cutoff_hz: 15.0,
            seed: 11,
        }
    }
}

impl SensingConfig {
    /// Its real parameters, with units and admissible ranges.
    pub const FIELDS: [Field<SensingConfig>; 3] = [
        field!(
            SensingConfig,
            position_noise_m,
            "m",
            Bound::non_negative(1.0),
            "Position noise, standard deviation per axis"
        ),
        field!(
            SensingConfig,
            attitude_noise_rad,
            "rad",
            Bound::non_negative(1.0),
            "Attitude noise, standard deviation per axis"
        ),
        field!(
            SensingConfig,
            velocity_cutoff_hz,
            "Hz",
            Bound::positive(1e6),
            "Cut-off of the velocity filter"
        ),
    ];

    pub fn validate(&self) -> Result<(), String> {
        check_fields("sensing.", &Self::FIELDS, self)
    }
}

/// The measurement model's state.
#[derive(Clone, Debug)]
pub struct Sensor {
    cfg: SensingConfig,
    rng: ChaCha8Rng,
    /// Last noisy positions and filtered velocities, and when (load, quadrotor).
    last: Option<(f64, Vector3<f64>, Vector3<f64>, Vector3<f64>, Vector3<f64>)>,
}

impl Sensor {
    pub fn new(cfg: &SensingConfig) -> Self {
        Sensor {
            cfg: cfg.clone(),
            rng: ChaCha8Rng::seed_from_u64(cfg.seed),
            last: None,
        }
    }

    fn gauss3(&mut self, sigma: f64) -> Vector3<f64> {
        let mut g = || -> f64 { StandardNormal.sample(&mut self.rng) };
        Vector3::new(g(), g(), g()) * sigma
    }

    /// The motion-capture loop's memory: the time of its last sample [s] and, at that sample,
    /// the noisy load and quadrotor positions [m] and filtered velocities [m/s]; `None` before
    /// the first sample or without motion capture.
    pub fn memory(&self) -> Option<(f64, [Vector3<f64>; 4])> {
        self.last.map(|(t, pl, pq, vl, vq)| (t, [pl, pq, vl, vq]))
    }

    /// Set what [`Sensor::memory`] returns.
    pub fn set_memory(&mut self, memory: Option<(f64, [Vector3<f64>; 4])>) {
        self.last = memory.map(|(t, [pl, pq, vl, vq])| (t, pl, pq, vl, vq));
    }

    /// What the controller receives at time `t` [s] for the true state `truth`.
    pub fn measure(&mut self, t: f64, truth: &Measurement) -> Measurement {
        if !self.cfg.motion_capture {
            return *truth;
        }
        let p_l = truth.load_position + self.gauss3(self.cfg.position_noise_m);
        let p_q = truth.quad_position + self.gauss3(self.cfg.position_noise_m);
        let attitude = truth.attitude * exp_so3(&self.gauss3(self.cfg.attitude_noise_rad));
        let (v_l, v_q) = match self.last {
            Some((t0, pl0, pq0, vl0, vq0)) if t > t0 => {
                let dt = t - t0;
                let alpha =
                    1.0 - (-2.0 * std::f64::consts::PI * self.cfg.velocity_cutoff_hz * dt).exp();
                (
                    vl0 + ((p_l - pl0) / dt - vl0) * alpha,
                    vq0 + ((p_q - pq0) / dt - vq0) * alpha,
                )
            }
            Some((_, _, _, vl0, vq0)) => (vl0, vq0),
            None => (truth.load_velocity, truth.quad_velocity),
        };
        self.last = Some((t, p_l, p_q, v_l, v_q));
        Measurement {
            load_position: p_l,
            load_velocity: v_l,
            quad_position: p_q,
            quad_velocity: v_q,
            attitude,
        }
    }
}
