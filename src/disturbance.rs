//! External disturbances on the load and the quadrotor, as data ([`DisturbanceConfig`]) and as
//! a seeded, reproducible generator ([`Disturbances`]).
//!
//! Brownian model of Sec. VI, per body: `ḋ = (-d + a ⊙ w) ⊙ β`, with `β = [16.5, 15, 19]` [1/s],
//! `a_L = [1.6, 1.5, 2.2]`, `a_Q = [3.2, 3, 4.4]` [N], and `w` zero-mean Gaussian, drawn once per
//! sample time `T_s` and held, with variance `noise_power` (docs/control-law.md §3, misprint 10: "noise power 1e-3" is
//! variance 1e-3 per 1 ms sample). Between samples the filter is solved exactly.

use crate::plant::ExternalForces;
use controller::field;
use controller::fields::{Bound, Field, check_fields};
use controller::state::{StateReader, StateWriter};
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// Which body a force acts on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Body {
    Load,
    Quad,
}

/// An impulse `J` [N·s] on one body at time `t_s`, applied as the force `J/dt` over the plant
/// step that contains `t_s`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Impulse {
    pub t_s: f64,
    pub body: Body,
    pub impulse_ns: [f64; 3],
}

/// A steady wind from `from_s` to `to_s` [s] with velocity `velocity_m_s` [m/s] (paper frame).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindPhase {
    pub from_s: f64,
    pub to_s: f64,
    pub velocity_m_s: [f64; 3],
}

/// Disturbances of a scenario. Defaults: the paper's Brownian model, seed 1, nothing else.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DisturbanceConfig {
    /// Turn the Brownian model on.
    pub brownian: bool,
    /// Seed of the Gaussian sequence (same seed, same run).
    pub seed: u64,
    /// Sample time `T_s` of `w` [s]. Default 1e-3.
    pub sample_time_s: f64,
    /// Variance of each component of `w` per sample. Default 1e-3.
    pub noise_power: f64,
    /// `β` [1/s]. Default [16.5, 15, 19].
    pub rate: [f64; 3],
    /// `a_L` [N]. Default [1.6, 1.5, 2.2].
    pub a_load: [f64; 3],
    /// `a_Q` [N]. Default [3.2, 3, 4.4].
    pub a_quad: [f64; 3],
    /// A constant force on the load [N], inertial frame.
    pub constant_load_n: [f64; 3],
    /// A constant force on the quadrotor [N], inertial frame.
    pub constant_quad_n: [f64; 3],
    pub impulses: Vec<Impulse>,
    /// Wind phases; each body feels the drag `k |w - v| (w - v)`.
    pub wind: Vec<WindPhase>,
    /// Drag constant `k = ½ ρ C_d A` of the load [kg/m]. Default 3.8e-4 (a 2 cm sphere).
    pub drag_load_kg_m: f64,
    /// Drag constant of the quadrotor [kg/m]. Default 1.2e-2 (about 0.02 m², C_d = 1).
    pub drag_quad_kg_m: f64,
}

impl Default for DisturbanceConfig {
    fn default() -> Self {
        DisturbanceConfig {
            brownian: true,
            seed: 1,
            sample_time_s: 1e-3,
            noise_power: 1e-3,
            rate: [16.5, 15.0, 19.0],
            a_load: [1.6, 1.5, 2.2],
            a_quad: [3.2, 3.0, 4.4],
            constant_load_n: [0.0; 3],
            constant_quad_n: [0.0; 3],
            impulses: Vec::new(),
            wind: Vec::new(),
            drag_load_kg_m: 3.8e-4,
            drag_quad_kg_m: 1.2e-2,
        }
    }
}

impl DisturbanceConfig {
    /// Its real parameters, with units and admissible ranges.
    pub const FIELDS: [Field<DisturbanceConfig>; 4] = [
        field!(
            DisturbanceConfig,
            sample_time_s,
            "s",
            Bound::positive(1e3),
            "Sample time of the Brownian disturbance"
        ),
        field!(
            DisturbanceConfig,
            noise_power,
            "",
            Bound::non_negative(1e6),
            "Noise power of the Brownian disturbance"
        ),
        field!(
            DisturbanceConfig,
            drag_load_kg_m,
            "kg/m",
            Bound::non_negative(1e3),
            "Quadratic drag coefficient of the load"
        ),
        field!(
            DisturbanceConfig,
            drag_quad_kg_m,
            "kg/m",
            Bound::non_negative(1e3),
            "Quadratic drag coefficient of the quadrotor"
        ),
    ];

    pub fn validate(&self) -> Result<(), String> {
        check_fields("disturbance.", &Self::FIELDS, self)?;
        let vectors = [
            ("rate", self.rate),
            ("a_load", self.a_load),
            ("a_quad", self.a_quad),
            ("constant_load_n", self.constant_load_n),
            ("constant_quad_n", self.constant_quad_n),
        ];
        for (name, v) in vectors {
            if v.iter().any(|x| !x.is_finite()) {
                return Err(format!("disturbance.{name} must be finite, got {v:?}"));
            }
        }
        if self.rate.iter().any(|&b| b < 0.0) {
            return Err(format!(
                "disturbance.rate must be non-negative, got {:?}",
                self.rate
            ));
        }
        for (i, w) in self.wind.iter().enumerate() {
            if !(w.from_s.is_finite()
                && w.to_s.is_finite()
                && w.from_s <= w.to_s
                && w.velocity_m_s.iter().all(|x| x.is_finite()))
            {
                return Err(format!(
                    "disturbance.wind[{i}] must be finite with from_s <= to_s"
                ));
            }
        }
        for (i, imp) in self.impulses.iter().enumerate() {
            if !imp.t_s.is_finite() || imp.impulse_ns.iter().any(|x| !x.is_finite()) {
                return Err(format!("disturbance.impulses[{i}] must be finite"));
            }
        }
        Ok(())
    }
}

/// The disturbance generator: call [`Disturbances::forces`] with non-decreasing times.
#[derive(Clone, Debug)]
pub struct Disturbances {
    cfg: DisturbanceConfig,
    rng: ChaCha8Rng,
    /// Brownian states `d_L`, `d_Q` at `next_sample - T_s`.
    d_load: Vector3<f64>,
    d_quad: Vector3<f64>,
    /// Held noise inputs `a ⊙ w` since the last sample.
    u_load: Vector3<f64>,
    u_quad: Vector3<f64>,
    /// Samples drawn so far; the last one at `(samples - 1) T_s`.
    samples: u64,
    /// `e^{-β T_s}`, per component.
    decay: Vector3<f64>,
}

impl Disturbances {
    /// The state that evolves (the noise generator's position, the Brownian states, the held
    /// inputs, the sample count), for FMU state copies; the configuration is not included.
    pub fn save_state(&self, w: &mut StateWriter) {
        let pos = self.rng.get_word_pos();
        w.u64((pos >> 64) as u64);
        w.u64(pos as u64);
        for v in [&self.d_load, &self.d_quad, &self.u_load, &self.u_quad] {
            w.v3(v);
        }
        w.u64(self.samples);
    }

    /// Restore what [`Disturbances::save_state`] wrote, into disturbances built from the same
    /// configuration.
    pub fn restore_state(&mut self, r: &mut StateReader) -> Result<(), String> {
        let pos = ((r.u64()? as u128) << 64) | r.u64()? as u128;
        let (d_load, d_quad, u_load, u_quad) = (r.v3()?, r.v3()?, r.v3()?, r.v3()?);
        let samples = r.u64()?;
        self.rng.set_word_pos(pos);
        (
            self.d_load,
            self.d_quad,
            self.u_load,
            self.u_quad,
            self.samples,
        ) = (d_load, d_quad, u_load, u_quad, samples);
        Ok(())
    }
}

impl Disturbances {
    pub fn new(cfg: &DisturbanceConfig) -> Self {
        let mut d = Disturbances {
            cfg: cfg.clone(),
            rng: ChaCha8Rng::seed_from_u64(cfg.seed),
            d_load: Vector3::zeros(),
            d_quad: Vector3::zeros(),
            u_load: Vector3::zeros(),
            u_quad: Vector3::zeros(),
            samples: 0,
            decay: Vector3::from_fn(|i, _| (-cfg.rate[i] * cfg.sample_time_s).exp()),
        };
        d.draw();
        d
    }

    fn draw(&mut self) {
        let sigma = self.cfg.noise_power.sqrt();
        let mut gauss = || -> f64 { StandardNormal.sample(&mut self.rng) };
        let w_l = Vector3::new(gauss(), gauss(), gauss()) * sigma;
        let w_q = Vector3::new(gauss(), gauss(), gauss()) * sigma;
        self.u_load = Vector3::from(self.cfg.a_load).component_mul(&w_l);
        self.u_quad = Vector3::from(self.cfg.a_quad).component_mul(&w_q);
    }

    /// Exact solution of `ḋ = (-d + u) ⊙ β` over a step with decay `e^{-β h}`, `u` held.
    fn filter(d: &Vector3<f64>, u: &Vector3<f64>, decay: &Vector3<f64>) -> Vector3<f64> {
        d.component_mul(decay) + u.component_mul(&decay.map(|e| 1.0 - e))
    }

    /// The Brownian forces `(d_L, d_Q)` at time `t` [N].
    pub fn brownian_at(&mut self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        if !self.cfg.brownian {
            return (Vector3::zeros(), Vector3::zeros());
        }
        let ts = self.cfg.sample_time_s;
        // index of the last sample at or before t (robust to round-off in a host's clock)
        let due = (t / ts + 1e-6).floor().max(0.0) as u64;
        while self.samples < due {
            self.d_load = Self::filter(&self.d_load, &self.u_load, &self.decay);
            self.d_quad = Self::filter(&self.d_quad, &self.u_quad, &self.decay);
            self.samples += 1;
            self.draw();
        }
        let h = t - self.samples as f64 * ts;
        if h <= 1e-6 * ts {
            return (self.d_load, self.d_quad);
        }
        let decay = Vector3::from_fn(|i, _| (-self.cfg.rate[i] * h).exp());
        (
            Self::filter(&self.d_load, &self.u_load, &decay),
            Self::filter(&self.d_quad, &self.u_quad, &decay),
        )
    }

    /// The wind velocity at `t` [m/s] (zero outside every phase).
    pub fn wind_at(&self, t: f64) -> Vector3<f64> {
        self.cfg
            .wind
            .iter()
            .filter(|w| t >= w.from_s && t < w.to_s)
            .map(|w| Vector3::from(w.velocity_m_s))
            .sum()
    }

    /// Drag forces on (load, quadrotor) at `t` for their velocities [N].
    pub fn drag(
        &self,
        t: f64,
        v_load: &Vector3<f64>,
        v_quad: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let w = self.wind_at(t);
        if w == Vector3::zeros() {
            return (Vector3::zeros(), Vector3::zeros());
        }
        self.drag_in(&w, v_load, v_quad)
    }

    /// The quadratic drag `k |w - v| (w - v)` on the load and the quadrotor in the wind `w`
    /// (zero for still air too, where the realism's drag asks for it) [N].
    pub fn drag_in(
        &self,
        w: &Vector3<f64>,
        v_load: &Vector3<f64>,
        v_quad: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let f = |k: f64, v: &Vector3<f64>| {
            let rel = w - v;
            rel * (k * rel.norm())
        };
        (
            f(self.cfg.drag_load_kg_m, v_load),
            f(self.cfg.drag_quad_kg_m, v_quad),
        )
    }

    /// All external forces to hold over the plant step `[t, t + dt)` [N], except wind drag.
    pub fn forces(&mut self, t: f64, dt: f64) -> ExternalForces {
        let (mut load, mut quad) = self.brownian_at(t);
        load += Vector3::from(self.cfg.constant_load_n);
        quad += Vector3::from(self.cfg.constant_quad_n);
        // the step that holds an impulse is found by index, so float round-off in t cannot
        // place it in two steps (or none)
        let step = |x: f64| (x / dt + 1e-6).floor();
        for imp in &self.cfg.impulses {
            if step(imp.t_s) == step(t) {
                let f = Vector3::from(imp.impulse_ns) / dt;
                match imp.body {
                    Body::Load => load += f,
                    Body::Quad => quad += f,
                }
            }
        }
        ExternalForces { load, quad }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_sequence_other_seed_other_sequence() {
        let cfg = DisturbanceConfig::default();
        let mut a = Disturbances::new(&cfg);
        let mut b = Disturbances::new(&cfg);
        let mut c = Disturbances::new(&DisturbanceConfig {
            seed: 2,
            ..cfg.clone()
        });
        for i in 0..100 {
            let t = i as f64 * 1e-3;
            let (fa, fb, fc) = (a.forces(t, 1e-3), b.forces(t, 1e-3), c.forces(t, 1e-3));
            assert_eq!(fa, fb);
            if i > 1 {
                assert_ne!(fa, fc);
            }
        }
    }

    /// Stationary variance of the sampled filter: `σ² a² (1-e^{-βT})² / (1-e^{-2βT})`.
    #[test]
    fn brownian_variance_matches_the_discrete_filter_theory() {
        let cfg = DisturbanceConfig::default();
        let mut d = Disturbances::new(&cfg);
        let n = 400_000;
        let mut sum2 = Vector3::zeros();
        for i in 0..n {
            let (l, _) = d.brownian_at(i as f64 * 1e-3);
            if i > 1000 {
                sum2 += l.component_mul(&l);
            }
        }
        let var = sum2 / (n - 1001) as f64;
        for k in 0..3 {
            let e = (-cfg.rate[k] * 1e-3f64).exp();
            let theory =
                cfg.noise_power * cfg.a_load[k].powi(2) * (1.0 - e).powi(2) / (1.0 - e * e);
            assert!(
                (var[k] / theory - 1.0).abs() < 0.05,
                "component {k}: {} vs {}",
                var[k],
                theory
            );
        }
    }

    #[test]
    fn impulse_on_a_step_boundary_lands_once_despite_round_off() {
        let cfg = DisturbanceConfig {
            brownian: false,
            impulses: vec![Impulse {
                t_s: 5.0,
                body: Body::Load,
                impulse_ns: [0.03, 0.0, 0.0],
            }],
            ..Default::default()
        };
        let mut d = Disturbances::new(&cfg);
        let dt = 1e-3;
        // the runner's clock: control steps of 10 ms, 10 plant steps each
        let mut total = 0.0;
        for i in 0..1000 {
            for k in 0..10 {
                let t = i as f64 * 0.01 + k as f64 * dt;
                total += d.forces(t, dt).load.x * dt;
            }
        }
        assert!((total - 0.03).abs() < 1e-12, "applied {total} N s");
    }

    #[test]
    fn impulse_lands_in_exactly_one_step() {
        let cfg = DisturbanceConfig {
            brownian: false,
            impulses: vec![Impulse {
                t_s: 0.0105,
                body: Body::Load,
                impulse_ns: [0.1, 0.0, 0.0],
            }],
            ..Default::default()
        };
        let mut d = Disturbances::new(&cfg);
        let dt = 1e-3;
        let total: f64 = (0..100)
            .map(|i| d.forces(i as f64 * dt, dt).load.x * dt)
            .sum();
        assert!((total - 0.1).abs() < 1e-15);
    }
}
