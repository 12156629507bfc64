//! The attitude prediction (docs/control-law.md §12): the rotation the airframe's rate loop and
//! motors still owe the law's held body-rate commands, from a model of them driven by those
//! commands alone.

use crate::math::exp_so3;
use nalgebra::{Matrix3, Vector3};

/// The model's body rates `Ω̂` follow the commanded `u` through the rate loop `K` (per axis)
/// and the motors' lag `τ_m`: `Ω̂̇ = α̂`, `τ_m α̂̇ = K(u - Ω̂) - α̂` (`Ω̂̇ = K(u - Ω̂)` when
/// `τ_m = 0`). The rotation still owed, `θ = ∫(u - Ω̂) dt`, is the response of
/// `(1 - G(s))/s = (τ_m s + 1)/(τ_m s² + s + K)` to `u`, which is `θ = (Ω̂ + τ_m α̂)/K`: no
/// integrator of its own (one would add an undamped mode to the loop). Body frame [rad/s,
/// rad/s², rad].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudePredictor {
    /// Time the state is at [s].
    pub t: f64,
    pub omega: Vector3<f64>,
    pub alpha: Vector3<f64>,
    /// The rotation still owed [rad] (from `omega`, `alpha`).
    pub theta: Vector3<f64>,
    /// The command held since `t` [rad/s].
    pub u: Vector3<f64>,
}

impl AttitudePredictor {
    /// Numbers in [`AttitudePredictor::to_vector`]: `Ω̂`, `α̂`, `u`.
    pub const LEN: usize = 9;

    pub fn start(t: f64) -> Self {
        AttitudePredictor {
            t,
            omega: Vector3::zeros(),
            alpha: Vector3::zeros(),
            theta: Vector3::zeros(),
            u: Vector3::zeros(),
        }
    }

    /// The state at `t`, the command `u` held since `self.t` (substeps of at most 0.25 ms;
    /// semi-implicit Euler, exact for `τ_m = 0`).
    pub fn advance(&self, t: f64, k: &[f64; 3], tau_m: f64) -> Self {
        let dt = t - self.t;
        if !(dt > 0.0) {
            return *self;
        }
        let n = ((dt / 2.5e-4).ceil() as usize).clamp(1, 4000);
        let h = dt / n as f64;
        let mut s = *self;
        for _ in 0..n {
            for i in 0..3 {
                let drive = k[i] * (s.u[i] - s.omega[i]);
                if tau_m > 0.0 {
                    // semi-implicit Euler: α first, then Ω with the new α
                    let a = (s.alpha[i] + h / tau_m * drive) / (1.0 + h / tau_m);
                    s.alpha[i] = a;
                    s.omega[i] += h * a;
                } else {
                    let e = (-k[i] * h).exp();
                    s.omega[i] = s.u[i] + (s.omega[i] - s.u[i]) * e;
                    s.alpha[i] = drive;
                }
            }
        }
        s.t = t;
        s.theta = Self::owed(&s.omega, &s.alpha, k, tau_m);
        s
    }

    /// `θ = (Ω̂ + τ_m α̂)/K`.
    fn owed(omega: &Vector3<f64>, alpha: &Vector3<f64>, k: &[f64; 3], tau_m: f64) -> Vector3<f64> {
        Vector3::from_fn(|i, _| (omega[i] + tau_m * alpha[i]) / k[i])
    }

    /// `R exp(S(θ))`: the measured attitude turned by the rotation still owed.
    pub fn predicted(&self, attitude: &Matrix3<f64>) -> Matrix3<f64> {
        attitude * exp_so3(&self.theta)
    }

    /// `Ω̂`, `α̂`, `u`.
    pub fn to_vector(&self) -> [f64; Self::LEN] {
        let mut x = [0.0; Self::LEN];
        for i in 0..3 {
            x[i] = self.omega[i];
            x[3 + i] = self.alpha[i];
            x[6 + i] = self.u[i];
        }
        x
    }

    /// From [`AttitudePredictor::to_vector`]'s numbers at `t`.
    pub fn from_vector(t: f64, x: &[f64], k: &[f64; 3], tau_m: f64) -> Self {
        let v = |i: usize| Vector3::new(x[i], x[i + 1], x[i + 2]);
        let (omega, alpha) = (v(0), v(3));
        AttitudePredictor {
            t,
            theta: Self::owed(&omega, &alpha, k, tau_m),
            omega,
            alpha,
            u: v(6),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// RK4 on one axis of `Ω̇ = α`, `τ α̇ = K(u - Ω) - α`, `θ̇ = u - Ω` (the owed rotation
    /// integrated directly): an independent reference for the predictor's `θ`.
    fn reference(x: [f64; 3], u: f64, k: f64, tau: f64, dt: f64, n: usize) -> [f64; 3] {
        let f = |x: [f64; 3]| [x[1], (k * (u - x[0]) - x[1]) / tau, u - x[0]];
        let mut x = x;
        let h = dt / n as f64;
        for _ in 0..n {
            let add = |a: [f64; 3], b: [f64; 3], s: f64| {
                [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
            };
            let k1 = f(x);
            let k2 = f(add(x, k1, h / 2.0));
            let k3 = f(add(x, k2, h / 2.0));
            let k4 = f(add(x, k3, h));
            for i in 0..3 {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        x
    }

    #[test]
    fn the_owed_rotation_is_the_integral_of_command_minus_delivered_rate() {
        let (k, tau, h) = ([40.0, 40.0, 20.0], 0.02, 0.01);
        let mut p = AttitudePredictor::start(0.0);
        let mut refs = [[0.0; 3]; 3];
        for step in 0..300 {
            p.u = Vector3::new((step as f64 * 0.05).sin(), 0.3, -0.2 * (step % 7) as f64);
            for (i, r) in refs.iter_mut().enumerate() {
                *r = reference(*r, p.u[i], k[i], tau, h, 1000);
            }
            p = p.advance((step + 1) as f64 * h, &k, tau);
        }
        for i in 0..3 {
            // the model's rate and the closed-form owed rotation against the reference, to the
            // predictor's own first-order discretisation (0.25 ms substeps)
            assert!(
                (p.omega[i] - refs[i][0]).abs() < 1e-2 * refs[i][0].abs().max(0.05),
                "axis {i}: {} vs {}",
                p.omega[i],
                refs[i][0]
            );
            assert!(
                (p.theta[i] - refs[i][2]).abs() < 1e-2 * refs[i][2].abs().max(1e-3),
                "axis {i}: {} vs {}",
                p.theta[i],
                refs[i][2]
            );
        }
        // a command held long enough is owed u/K about each axis
        p.u = Vector3::new(1.0, -2.0, 0.5);
        let p = p.advance(5.0, &k, tau);
        assert!((p.theta - Vector3::new(1.0 / 40.0, -2.0 / 40.0, 0.5 / 20.0)).norm() < 1e-9);
    }
}
