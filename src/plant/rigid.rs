//! The rigid analytic plant: the same physics as the MuJoCo model, written independently, to
//! cross-check it. Paper frame (`e3` down, body forward-right-down).
//!
//! - Quadrotor: rigid body, `m_Q v̇_Q = -F R e3 + m_Q g e3 + d_Q - λ n`,
//!   `J Ω̇ = τ - Ω × JΩ + o × Rᵀ(-λ n)`, `Ṙ = R S(Ω)`; rotor thrusts `f` follow the flight
//!   controller's commands through the first-order lag `ḟ = (u - f)/τ_m`, solved exactly over a
//!   step; `[F, τ] = A f` (the vehicle's allocation).
//! - Load: `m_L v̇_L = λ n + m_L g e3 + d_L`.
//! - Cable from the tether point `p_t = p_Q + R o` to the load, `n = (p_t - p_L)/|p_t - p_L|`:
//!   **taut**, `|p_t - p_L| = ℓ` is a constraint whose tension `λ` makes its second derivative
//!   zero; when that `λ` would be negative the cable goes **slack** (`λ = 0`, free flight);
//!   when a slack cable reaches `ℓ` while lengthening, the event is located within the step
//!   (bisection) and an inelastic impulse along `n` at the tether point stops the stretching.
//! - Integration: RK4 with the rotor thrusts exact at each stage; after a taut step, the length
//!   and its rate are projected back onto the constraint (round-off only).

use super::{ExternalForces, Plant, StepReport};
use controller::math::{e3, orthonormalize, skew};
use controller::state::{StateReader, StateWriter};
use controller::{Command, Measurement};
use mujoco_plant::{FlightController, RateLoopParams, RigidPhysics, RigidState, VehicleParams};
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

/// Whether the cable carries tension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cable {
    Taut,
    Slack,
}

/// The rigid analytic plant.
#[derive(Clone, Debug)]
pub struct RigidPlant {
    pub params: VehicleParams,
    pub state: RigidState,
    pub cable: Cable,
    pub t: f64,
    timestep: f64,
    flight: FlightController,
    allocation: Matrix4<f64>,
    j: Matrix3<f64>,
    j_inv: Matrix3<f64>,
    offset: Vector3<f64>,
    /// Tension at the start of the last physics step [N] (what MuJoCo's tension sensor reports
    /// after a step).
    tension: f64,
    /// Times at which the cable went slack and re-tautened [s].
    pub slack_events: Vec<f64>,
    pub taut_events: Vec<f64>,
    pub saturated: bool,
}

/// Time derivative of the continuous state.
#[derive(Clone, Copy)]
struct Rates {
    p_q: Vector3<f64>,
    v_q: Vector3<f64>,
    r: Matrix3<f64>,
    w: Vector3<f64>,
    p_l: Vector3<f64>,
    v_l: Vector3<f64>,
}

fn add(s: &RigidState, k: &Rates, h: f64) -> RigidState {
    RigidState {
        p_q: s.p_q + k.p_q * h,
        v_q: s.v_q + k.v_q * h,
        attitude: s.attitude + k.r * h,
        body_rates: s.body_rates + k.w * h,
        p_l: s.p_l + k.p_l * h,
        v_l: s.v_l + k.v_l * h,
        rotor_thrusts: s.rotor_thrusts,
    }
}

impl RigidPlant {
    pub fn new(
        params: VehicleParams,
        rate_loop: RateLoopParams,
        timestep: f64,
        initial: &RigidState,
    ) -> Result<Self, String> {
        params.validate()?;
        rate_loop.validate()?;
        VehicleParams::check_timestep(timestep)?;
        let j = params.inertia_matrix();
        let mut plant = RigidPlant {
            flight: FlightController::new(&params, &rate_loop),
            allocation: params.allocation(),
            j,
            j_inv: j.try_inverse().ok_or("inertia is singular")?,
            offset: Vector3::from(params.airframe.tether_offset),
            params,
            state: *initial,
            cable: Cable::Taut,
            t: 0.0,
            timestep,
            tension: 0.0,
            slack_events: Vec::new(),
            taut_events: Vec::new(),
            saturated: false,
        };
        // shorter than ℓ: slack; at or beyond ℓ (e.g. a state taken from MuJoCo's slightly
        // elastic cable): taut, projected onto the ideal cable's constraint
        if plant.cable_vector(initial).norm() < params.model.ell - 1e-9 {
            plant.cable = Cable::Slack;
        } else {
            let mut s = plant.state;
            plant.project_onto_constraint(&mut s);
            plant.state = s;
        }
        let s = plant.state;
        plant.tension = plant
            .tension_at(&s, &s.rotor_thrusts, &ExternalForces::default())
            .max(0.0);
        Ok(plant)
    }

    /// `p_t - p_L`.
    fn cable_vector(&self, s: &RigidState) -> Vector3<f64> {
        s.tether(&self.offset) - s.p_l
    }

    /// Inverse effective mass of the cable direction: `1/m_Q + 1/m_L + kᵀJ⁻¹k`, `k = o × Rᵀn`.
    fn inverse_mass(&self, s: &RigidState, n: &Vector3<f64>) -> f64 {
        let k = self.offset.cross(&(s.attitude.transpose() * n));
        1.0 / self.params.model.m_q + 1.0 / self.params.model.m_l + k.dot(&(self.j_inv * k))
    }

    /// Accelerations without the cable: `(v̇_Q, Ω̇, v̇_L)`.
    fn free_accelerations(
        &self,
        s: &RigidState,
        f: &Vector4<f64>,
        ext: &ExternalForces,
    ) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let m = &self.params.model;
        let wrench = self.allocation * f; // [F, τx, τy, τz], body frame
        let torque = Vector3::new(wrench[1], wrench[2], wrench[3]);
        let w = s.body_rates;
        let a_q = (-(s.attitude * e3()) * wrench[0] + ext.quad) / m.m_q + e3() * m.g;
        let alpha = self.j_inv * (torque - w.cross(&(self.j * w)));
        let a_l = ext.load / m.m_l + e3() * m.g;
        (a_q, alpha, a_l)
    }

    /// The taut-cable tension `λ` [N] that keeps `|p_t - p_L|` constant (may be negative).
    fn tension_at(&self, s: &RigidState, f: &Vector4<f64>, ext: &ExternalForces) -> f64 {
        let d = self.cable_vector(s);
        let n = d / d.norm();
        let (a_q, alpha, a_l) = self.free_accelerations(s, f, ext);
        let (r, w, o) = (s.attitude, s.body_rates, self.offset);
        let v_rel = s.v_q + r * w.cross(&o) - s.v_l;
        let a_rel = a_q + r * (alpha.cross(&o) + w.cross(&w.cross(&o))) - a_l;
        (d.dot(&a_rel) + v_rel.norm_squared()) / (d.norm() * self.inverse_mass(s, &n))
    }

    fn rates(
        &self,
        s: &RigidState,
        f: &Vector4<f64>,
        ext: &ExternalForces,
        cable: Cable,
    ) -> (Rates, f64) {
        let m = &self.params.model;
        let (mut a_q, mut alpha, mut a_l) = self.free_accelerations(s, f, ext);
        let mut lambda = 0.0;
        if cable == Cable::Taut {
            lambda = self.tension_at(s, f, ext);
            let d = self.cable_vector(s);
            let n = d / d.norm();
            a_q -= n * (lambda / m.m_q);
            alpha -= self.j_inv * (self.offset.cross(&(s.attitude.transpose() * n)) * lambda);
            a_l += n * (lambda / m.m_l);
        }
        let rates = Rates {
            p_q: s.v_q,
            v_q: a_q,
            r: s.attitude * skew(&s.body_rates),
            w: alpha,
            p_l: s.v_l,
            v_l: a_l,
        };
        (rates, lambda)
    }

    /// RK4 over `h` in one cable mode, rotor thrusts `f(τ) = u + (f0 - u) e^{-τ/τ_m}`.
    fn integrate(
        &self,
        s0: &RigidState,
        u: &Vector4<f64>,
        ext: &ExternalForces,
        cable: Cable,
        h: f64,
    ) -> RigidState {
        let tau_m = self.params.airframe.motor_time_constant;
        let f_at = |tau: f64| u + (s0.rotor_thrusts - u) * (-tau / tau_m).exp();
        let (k1, _) = self.rates(s0, &f_at(0.0), ext, cable);
        let (k2, _) = self.rates(&add(s0, &k1, h / 2.0), &f_at(h / 2.0), ext, cable);
        let (k3, _) = self.rates(&add(s0, &k2, h / 2.0), &f_at(h / 2.0), ext, cable);
        let (k4, _) = self.rates(&add(s0, &k3, h), &f_at(h), ext, cable);
        let combo = |a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>, d: Vector3<f64>| {
            (a + (b + c) * 2.0 + d) * (h / 6.0)
        };
        let mut s = RigidState {
            p_q: s0.p_q + combo(k1.p_q, k2.p_q, k3.p_q, k4.p_q),
            v_q: s0.v_q + combo(k1.v_q, k2.v_q, k3.v_q, k4.v_q),
            attitude: orthonormalize(
                &(s0.attitude + (k1.r + (k2.r + k3.r) * 2.0 + k4.r) * (h / 6.0)),
            ),
            body_rates: s0.body_rates + combo(k1.w, k2.w, k3.w, k4.w),
            p_l: s0.p_l + combo(k1.p_l, k2.p_l, k3.p_l, k4.p_l),
            v_l: s0.v_l + combo(k1.v_l, k2.v_l, k3.v_l, k4.v_l),
            rotor_thrusts: f_at(h),
        };
        if cable == Cable::Taut {
            self.project_onto_constraint(&mut s);
        }
        s
    }

    /// Remove round-off drift: length back to `ℓ` (centre of mass kept), a stretching rate to 0
    /// (a cable only pulls: an approaching rate is left alone, and makes the cable slack).
    fn project_onto_constraint(&self, s: &mut RigidState) {
        let m = &self.params.model;
        let d = self.cable_vector(s);
        let n = d / d.norm();
        let excess = d.norm() - m.ell;
        s.p_l += n * (excess * m.m_q / (m.m_q + m.m_l));
        s.p_q -= n * (excess * m.m_l / (m.m_q + m.m_l));
        let p = self.stretch_rate(s, &n).max(0.0) / self.inverse_mass(s, &n);
        self.apply_impulse(s, &n, p);
    }

    /// `nᵀ(v_t - v_L)`: positive when the cable lengthens.
    fn stretch_rate(&self, s: &RigidState, n: &Vector3<f64>) -> f64 {
        n.dot(&(s.v_q + s.attitude * s.body_rates.cross(&self.offset) - s.v_l))
    }

    /// An impulse `P` pulling the tether point and the load together along `n`.
    fn apply_impulse(&self, s: &mut RigidState, n: &Vector3<f64>, p: f64) {
        let m = &self.params.model;
        s.v_q -= n * (p / m.m_q);
        s.body_rates -= self.j_inv * (self.offset.cross(&(s.attitude.transpose() * n)) * p);
        s.v_l += n * (p / m.m_l);
    }

    /// One physics step of `h` with the command and forces held.
    fn advance(&mut self, command: &Command, ext: &ExternalForces, h: f64) -> StepReport {
        let rotors =
            self.flight
                .rotor_command(command.thrust, &command.body_rates, &self.state.body_rates);
        self.saturated = rotors.saturated;
        let u = rotors.thrusts;
        let s0 = self.state;
        if self.cable == Cable::Taut {
            let lambda = self.tension_at(&s0, &s0.rotor_thrusts, ext);
            let d = self.cable_vector(&s0);
            // a cable pulls, never pushes: slack if it would need to push or its ends approach
            if lambda < 0.0 || self.stretch_rate(&s0, &(d / d.norm())) < -1e-6 {
                self.cable = Cable::Slack;
                self.slack_events.push(self.t);
            }
            self.tension = lambda.max(0.0);
        } else {
            self.tension = 0.0;
        }
        let ell = self.params.model.ell;
        let mut next = self.integrate(&s0, &u, ext, self.cable, h);
        if self.cable == Cable::Slack && self.cable_vector(&next).norm() >= ell {
            // Locate the re-taut event: the first fraction of the step at which |p_t - p_L| = ℓ.
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if self
                    .cable_vector(&self.integrate(&s0, &u, ext, Cable::Slack, mid * h))
                    .norm()
                    >= ell
                {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let mut at = self.integrate(&s0, &u, ext, Cable::Slack, hi * h);
            let d = self.cable_vector(&at);
            let n = d / d.norm();
            let rate = self.stretch_rate(&at, &n);
            if rate > 0.0 {
                let p = rate / self.inverse_mass(&at, &n);
                self.apply_impulse(&mut at, &n, p);
            }
            self.cable = Cable::Taut;
            self.taut_events.push(self.t + hi * h);
            next = self.integrate(&at, &u, ext, Cable::Taut, (1.0 - hi) * h);
        }
        self.state = next;
        self.t += h;
        StepReport {
            tension: self.tension,
            slack: self.cable == Cable::Slack,
            saturated: self.saturated,
        }
    }

    /// Cable tension at the start of the last physics step [N].
    pub fn tension(&self) -> f64 {
        self.tension
    }

    /// The state, the cable's mode, the time, the last tension and saturation, for FMU state
    /// copies (the slack and re-taut event logs are not included).
    pub fn save_state(&self, w: &mut StateWriter) {
        let s = &self.state;
        w.v3(&s.p_q);
        w.v3(&s.v_q);
        w.m3(&s.attitude);
        w.v3(&s.body_rates);
        w.v3(&s.p_l);
        w.v3(&s.v_l);
        w.v4(&s.rotor_thrusts);
        w.u8((self.cable == Cable::Slack) as u8);
        w.f64(self.t);
        w.f64(self.tension);
        w.u8(self.saturated as u8);
    }

    /// Restore what [`RigidPlant::save_state`] wrote, into a plant built from the same
    /// parameters.
    pub fn restore_state(&mut self, r: &mut StateReader) -> Result<(), String> {
        let state = RigidState {
            p_q: r.v3()?,
            v_q: r.v3()?,
            attitude: r.m3()?,
            body_rates: r.v3()?,
            p_l: r.v3()?,
            v_l: r.v3()?,
            rotor_thrusts: r.v4()?,
        };
        let cable = if r.u8()? != 0 {
            Cable::Slack
        } else {
            Cable::Taut
        };
        let (t, tension, saturated) = (r.f64()?, r.f64()?, r.u8()? != 0);
        (self.state, self.cable, self.t, self.tension, self.saturated) =
            (state, cable, t, tension, saturated);
        Ok(())
    }
}

impl RigidPhysics for RigidPlant {
    fn physics_step(&mut self, command: &Command, forces: &ExternalForces) -> StepReport {
        self.advance(command, forces, self.timestep)
    }
    fn rigid_state(&self) -> RigidState {
        self.state
    }
}

impl Plant for RigidPlant {
    fn measurement(&self) -> Measurement {
        self.state.measurement()
    }

    fn step(&mut self, command: &Command, forces: &ExternalForces) -> StepReport {
        self.physics_step(command, forces)
    }

    fn timestep(&self) -> f64 {
        self.timestep
    }

    fn time(&self) -> f64 {
        self.t
    }

    fn name(&self) -> &'static str {
        "rigid"
    }
}
