//! The paper-fidelity plant of Sec. III: point-mass quadrotor with attitude kinematics driven
//! directly by the commanded body rates, taut cable attached at the centre of mass.
//!
//! State: load position `p_L`, velocity `v_L`, cable direction `n` (load to quadrotor),
//! cable angular velocity `ω` (`ω ⊥ n`), attitude `R`. Then `p_Q = p_L + ℓ n` and
//! `v_Q = v_L + ℓ S(ω) n`, so `‖p_Q - p_L‖ = ℓ` holds by construction.
//!
//! Equations (inertial frame, `e3` down):
//! - (4) `m_L v̇_L = T_L n + m_L g e3 + d_L`, with the tension of Sec. III
//!   `T_L = m_L/(m_L+m_Q) [m_Q ℓ ‖ω‖² - (T r - d_Q + (m_Q/m_L) d_L)ᵀ n]`;
//! - `ṅ = S(ω) n` and, from (3)-(4), `ω̇ = S(n) [(-T r + d_Q)/m_Q - d_L/m_L] / ℓ`
//!   (the tension drops out of `S(n) n̈`);
//! - `Ṙ = R S(ω_Q)`, solved exactly over a step with the rates held: `R(t+h) = R exp(S(ω_Q) h)`.
//!
//! Integrator: classical RK4 on `(p_L, v_L, n, ω)` with `R` exact inside the step, then `n`
//! renormalised and `ω` projected onto `n`'s normal plane (removes round-off drift only).

use super::{ExternalForces, Plant, StepReport};
use controller::math::{e3, exp_so3, orthonormalize, renormalize};

use controller::state::{StateReader, StateWriter};
use controller::{Command, Measurement, ModelParams};
use nalgebra::{Matrix3, Vector3};

/// Initial condition of the system.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialState {
    /// `p_L(0)` [m].
    pub load_position: Vector3<f64>,
    /// `v_L(0)` [m/s].
    pub load_velocity: Vector3<f64>,
    /// `n(0)` (normalised on use).
    pub cable_direction: Vector3<f64>,
    /// `ω(0)` [rad/s] (its component along `n` is removed).
    pub cable_rate: Vector3<f64>,
    /// `R(0)`.
    pub attitude: Matrix3<f64>,
}

impl Default for InitialState {
    /// The paper's (Sec. VI): load at rest at `[0.5, 0, -1]`, `n = -e3`, `ω = 0`, `R = I`.
    fn default() -> Self {
        InitialState {
            load_position: Vector3::new(0.5, 0.0, -1.0),
            load_velocity: Vector3::zeros(),
            cable_direction: -e3(),
            cable_rate: Vector3::zeros(),
            attitude: Matrix3::identity(),
        }
    }
}

/// State of the paper-fidelity plant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperState {
    pub p_l: Vector3<f64>,
    pub v_l: Vector3<f64>,
    pub n: Vector3<f64>,
    pub omega: Vector3<f64>,
    pub attitude: Matrix3<f64>,
    pub t: f64,
}

/// The plant of Sec. III with the **true** parameters.
#[derive(Clone, Debug)]
pub struct PaperPlant {
    pub params: ModelParams,
    pub state: PaperState,
    /// The step [s] of [`Plant::step`].
    pub dt: f64,
    last_tension: f64,
}

/// Derivative of the translational state `(p_L, v_L, n, ω)`.
type Rates = (Vector3<f64>, Vector3<f64>, Vector3<f64>, Vector3<f64>);

impl PaperPlant {
    /// The plant at `init`, stepping by `dt` [s] in [`Plant::step`].
    pub fn new(params: ModelParams, init: &InitialState, dt: f64) -> Self {
        let n = init.cable_direction.normalize();
        let state = PaperState {
            p_l: init.load_position,
            v_l: init.load_velocity,
            n,
            omega: init.cable_rate - n * n.dot(&init.cable_rate),
            attitude: orthonormalize(&init.attitude),
            t: 0.0,
        };
        PaperPlant {
            params,
            state,
            dt,
            last_tension: f64::NAN,
        }
    }

    /// Advance by `dt` [s] (RK4), the command and forces held; the tension during the step.
    pub fn advance(&mut self, command: &Command, forces: &ExternalForces, dt: f64) -> StepReport {
        let s = self.state;
        let thrust = command.thrust;
        let half = exp_so3(&(command.body_rates * (0.5 * dt)));
        let (r_half, r_full) = (s.attitude * half, s.attitude * half * half);
        let (r0, rh, r1) = (s.attitude * e3(), r_half * e3(), r_full * e3());
        let f = forces;
        let k1 = self.rates(&s.v_l, &s.n, &s.omega, thrust, &r0, f);
        let k2 = self.rates(
            &(s.v_l + k1.1 * (0.5 * dt)),
            &(s.n + k1.2 * (0.5 * dt)),
            &(s.omega + k1.3 * (0.5 * dt)),
            thrust,
            &rh,
            f,
        );
        let k3 = self.rates(
            &(s.v_l + k2.1 * (0.5 * dt)),
            &(s.n + k2.2 * (0.5 * dt)),
            &(s.omega + k2.3 * (0.5 * dt)),
            thrust,
            &rh,
            f,
        );
        let k4 = self.rates(
            &(s.v_l + k3.1 * dt),
            &(s.n + k3.2 * dt),
            &(s.omega + k3.3 * dt),
            thrust,
            &r1,
            f,
        );
        let w = dt / 6.0;
        let p_l = s.p_l + (k1.0 + (k2.0 + k3.0) * 2.0 + k4.0) * w;
        let v_l = s.v_l + (k1.1 + (k2.1 + k3.1) * 2.0 + k4.1) * w;
        let n = (s.n + (k1.2 + (k2.2 + k3.2) * 2.0 + k4.2) * w).normalize();
        let omega_raw = s.omega + (k1.3 + (k2.3 + k3.3) * 2.0 + k4.3) * w;
        let omega = omega_raw - n * n.dot(&omega_raw);
        self.last_tension = self.tension_at(&s.n, &s.omega, thrust, &r0, f);
        self.state = PaperState {
            p_l,
            v_l,
            n,
            omega,
            attitude: renormalize(&r_full),
            t: s.t + dt,
        };
        StepReport {
            tension: self.last_tension,
            slack: self.last_tension < 0.0,
            saturated: false,
        }
    }

    /// Cable tension `T_L` during the last step [N] (negative: the taut model needed a push).
    pub fn tension(&self) -> f64 {
        self.last_tension
    }

    /// The state (`p_L`, `v_L`, `n`, `ω`, `R`, `t`) and the last tension, for FMU state copies.
    pub fn save_state(&self, w: &mut StateWriter) {
        let s = &self.state;
        for v in [&s.p_l, &s.v_l, &s.n, &s.omega] {
            w.v3(v);
        }
        w.m3(&s.attitude);
        w.f64(s.t);
        w.f64(self.last_tension);
    }

    /// Restore what [`PaperPlant::save_state`] wrote.
    pub fn restore_state(&mut self, r: &mut StateReader) -> Result<(), String> {
        let state = PaperState {
            p_l: r.v3()?,
            v_l: r.v3()?,
            n: r.v3()?,
            omega: r.v3()?,
            attitude: r.m3()?,
            t: r.f64()?,
        };
        self.last_tension = r.f64()?;
        self.state = state;
        Ok(())
    }

    /// Cable tension `T_L` [N] (Sec. III, below (4)) at a state, thrust `T` along `-r`.
    pub fn tension_at(
        &self,
        n: &Vector3<f64>,
        omega: &Vector3<f64>,
        thrust: f64,
        r: &Vector3<f64>,
        f: &ExternalForces,
    ) -> f64 {
        let ModelParams { m_q, m_l, ell, .. } = self.params;
        m_l / (m_l + m_q)
            * (m_q * ell * omega.norm_squared()
                - (r * thrust - f.quad + f.load * (m_q / m_l)).dot(n))
    }

    fn rates(
        &self,
        v_l: &Vector3<f64>,
        n: &Vector3<f64>,
        omega: &Vector3<f64>,
        thrust: f64,
        r: &Vector3<f64>,
        f: &ExternalForces,
    ) -> Rates {
        let ModelParams { m_q, m_l, ell, g } = self.params;
        let t_l = self.tension_at(n, omega, thrust, r, f);
        let a_l = (n * t_l + f.load) / m_l + e3() * g; // (4)
        let n_dot = omega.cross(n);
        let omega_dot = n.cross(&((-r * thrust + f.quad) / m_q - f.load / m_l)) / ell;
        (*v_l, a_l, n_dot, omega_dot)
    }

    /// Total mechanical energy [J] with gravity along `+e3` (potential `-m g e3ᵀp`).
    pub fn energy(&self) -> f64 {
        let m = self.measurement();
        let ModelParams { m_q, m_l, g, .. } = self.params;
        0.5 * m_q * m.quad_velocity.norm_squared() + 0.5 * m_l * m.load_velocity.norm_squared()
            - g * (m_q * m.quad_position.z + m_l * m.load_position.z)
    }
}

impl Plant for PaperPlant {
    fn measurement(&self) -> Measurement {
        let s = &self.state;
        let ell = self.params.ell;
        Measurement {
            load_position: s.p_l,
            load_velocity: s.v_l,
            quad_position: s.p_l + s.n * ell,
            quad_velocity: s.v_l + s.omega.cross(&s.n) * ell,
            attitude: s.attitude,
        }
    }

    fn step(&mut self, command: &Command, forces: &ExternalForces) -> StepReport {
        self.advance(command, forces, self.dt)
    }

    fn timestep(&self) -> f64 {
        self.dt
    }

    fn time(&self) -> f64 {
        self.state.t
    }

    fn name(&self) -> &'static str {
        "analytic"
    }
}
