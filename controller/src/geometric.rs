//! The baseline `geometric`: the geometric controller of
//! K. Sreenath, T. Lee and V. Kumar, "Geometric control and differential flatness of a quadrotor
//! UAV with a cable-suspended load", IEEE CDC 2013, pp. 2269-2274 (cited below as [SLK13]).
//!
//! Three nested loops, each on its own configuration space:
//! 1. load position on R³: the force `A` and the desired cable direction `q_c = -A/‖A‖`;
//! 2. cable direction on S²: the thrust vector `F = F_n - F_pd - F_ff`;
//! 3. quadrotor attitude on SO(3): `R_c` from `b3_c ∥ F` and the heading, tracked at rate level.
//!
//! Conventions. [SLK13] writes `e3` up, thrust `f R e3` and the cable direction `q` from the
//! quadrotor to the load. This crate's frame has `e3` down and gravity `+g e3` (see `math.rs`);
//! the map between them, `diag(1, -1, -1)`, is a proper rotation, so every cross product carries
//! over. In this frame: `q = -n`, gravity enters as `-g e3` where [SLK13] has `+g e3`, the thrust
//! vector is `F = -T r` with `r = R e3` (body z, down), so `T = -Fᵀr` ([SLK13]'s `f = F·R e3`).
//!
//! What differs from [SLK13], and why:
//! - **Rate-level attitude loop.** [SLK13]'s third loop outputs moments. Our controllers command
//!   thrust and body rates (eq (21) of the UDE paper; the flight controller closes the rate
//!   loop), so the SO(3) loop here is its kinematic counterpart
//!   `Ω = Rᵀ R_c Ω_c - k_R e_R`, `e_R = ½ (R_cᵀ R - Rᵀ R_c)^∨`, which makes `e_R → 0` exponentially
//!   on the same error function.
//! - **Feedforward derivatives from flatness.** The S² loop needs `q̇_c, q̈_c` and the SO(3) loop
//!   `Ω_c`. [SLK13] leaves their computation to the implementer; here they come exactly from the
//!   reference by the system's differential flatness ([SLK13] Sec. V): with `a_d = p̈_d`,
//!   `q_d = -(a_d - g e3)/‖a_d - g e3‖` and the thrust vector
//!   `F_d = (m_Q + m_L)(a_d - g e3) - m_Q ℓ q̈_d`. `q_d = q_c` when the tracking errors are zero,
//!   and they use `p_d` up to its 5th derivative, which every reference here provides.

use crate::field;
use crate::fields::{Bound, Field, check_fields};
use crate::jet::VJet;
use crate::math::{e3, vee};
use crate::params::ModelParams;
use crate::state::{StateReader, StateWriter};
use crate::trajectory::TrajectoryPoint;
use crate::types::{
    Command, ControlError, ControlOutput, Controller, Diagnostics, GeometricTerms, LawTerms,
    Measurement, check_inputs,
};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

type V = VJet<4>;

/// Gains of [SLK13] (load position `k_x, k_v`, cable `k_q, k_ω`) and of the rate-level attitude
/// loop (`k_R`, which replaces [SLK13]'s `k_R, k_Ω`).
///
/// The defaults, with the Sec. VI masses (`M = m_Q + m_L = 0.26` kg, `m_Q ℓ = 0.126` kg·m):
/// - load: `k_x = k_v = 2M`, so the linearised load error obeys `ë + 2ė + 2e = 0`, the same
///   polynomial as the UDE law's nominal load loop with its default `k_p = k_2 = 1`
///   (`ė_v = -w`). The comparison then isolates what the estimators buy. (The stiffer
///   critically damped 2 rad/s pair, `k_x = k_v = 4M`, diverges from the 2 m initial error of
///   `exp-lissajous-1.0` under motion capture.)
/// - cable: critically damped at 8 rad/s, `k_q = 64 m_Q ℓ`, `k_ω = 16 m_Q ℓ`. The cascade needs
///   it well above the load loop: at 4 rad/s `sim-line` errs by 5.6 cm (1.3 cm at 8 rad/s).
/// - attitude: `k_R = 10` rad/s, inside the cable loop and outside the flight controller's
///   40 rad/s rate loop.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GeometricGains {
    /// `k_x` [N/m], load position error. Default 0.52.
    pub k_x: f64,
    /// `k_v` [N·s/m], load velocity error. Default 0.52.
    pub k_v: f64,
    /// `k_q` [N], cable direction error `e_q`. Default 8.064.
    pub k_q: f64,
    /// `k_ω` [N·s], cable rate error `e_q̇`. Default 2.016.
    pub k_omega: f64,
    /// `k_R` [1/s], attitude error `e_R` in the body-rate command. Default 10.
    pub k_r: f64,
}

impl Default for GeometricGains {
    fn default() -> Self {
        GeometricGains {
            k_x: 0.52,
            k_v: 0.52,
            k_q: 8.064,
            k_omega: 2.016,
            k_r: 10.0,
        }
    }
}

/// Everything the geometric controller is configured with.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct GeometricParams {
    /// The masses, cable length and gravity the controller believes.
    pub model: ModelParams,
    pub gains: GeometricGains,
    /// Desired yaw `ψ_d` [rad]: the heading `b1_d = [cos ψ_d, sin ψ_d, 0]`. Default 0.
    pub yaw_d: f64,
}

impl GeometricGains {
    pub const FIELDS: [Field<GeometricGains>; 5] = [
        field!(
            GeometricGains,
            k_x,
            "N/m",
            Bound::non_negative(1e6),
            "Geometric baseline: load position gain k_x"
        ),
        field!(
            GeometricGains,
            k_v,
            "N.s/m",
            Bound::non_negative(1e6),
            "Geometric baseline: load velocity gain k_v"
        ),
        field!(
            GeometricGains,
            k_q,
            "N",
            Bound::non_negative(1e6),
            "Geometric baseline: cable direction gain k_q"
        ),
        field!(
            GeometricGains,
            k_omega,
            "N.s",
            Bound::non_negative(1e6),
            "Geometric baseline: cable rate gain k_omega"
        ),
        field!(
            GeometricGains,
            k_r,
            "1/s",
            Bound::non_negative(1e6),
            "Geometric baseline: attitude gain k_R of the body-rate command"
        ),
    ];
}

impl GeometricParams {
    /// An error naming the first parameter that is out of range.
    pub fn validate(&self) -> Result<(), String> {
        self.model.validate()?;
        check_fields("geometric gain ", &GeometricGains::FIELDS, &self.gains)?;
        Bound::FINITE.check("yaw_d", "rad", self.yaw_d)
    }
}

/// The flat feedforward along the reference ([SLK13] Sec. V), inertial frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatFeedforward {
    /// `q_d`, `q̇_d` [1/s], `q̈_d` [1/s²]: the cable direction (quadrotor to load) and its rates.
    pub q: [Vector3<f64>; 3],
    /// The thrust axis `b3_d = F_d/‖F_d‖` (up at hover) and its rate [1/s].
    pub b3: [Vector3<f64>; 2],
}

/// `q_d` and `b3_d` with their derivatives from `p_d, …, p_d⁽⁵⁾`, by jets (exact).
pub fn flat_feedforward(model: &ModelParams, r: &TrajectoryPoint) -> FlatFeedforward {
    // a_d - g e3 with 3 exact derivatives (from p̈_d .. p_d⁽⁵⁾).
    let a = V::from_derivs(&r.p[2..6]).add_const(-e3() * model.g);
    // q_d = -(a_d - g e3)/‖a_d - g e3‖: the load hangs along its acceleration minus gravity.
    let q = -a.mul_scalar(&a.norm().recip());
    // F_d = (m_Q + m_L)(a_d - g e3) - m_Q ℓ q̈_d: the quadrotor's thrust vector.
    let f = a * (model.m_q + model.m_l) - q.d().d() * (model.m_q * model.ell);
    let b3 = f.mul_scalar(&f.norm().recip());
    FlatFeedforward {
        q: [q.deriv(0), q.deriv(1), q.deriv(2)],
        b3: [b3.deriv(0), b3.deriv(1)],
    }
}

/// `R_c = [b1_c, b3_c × b1_c, b3_c]` with `b3_c` given and `b1_c` the heading `b1_d` projected
/// onto the plane normal to `b3_c` ([SLK13] Sec. IV-C). Here `b3_c` is the desired body z axis
/// (down), i.e. `r_c`, so `b2_c = b3_c × b1_d / ‖·‖` and `b1_c = b2_c × b3_c`.
/// With `b3_c` given as a jet of 2 coefficients, also the rate `Ω_c = (R_cᵀ Ṙ_c)^∨` [rad/s, body].
fn desired_attitude(
    b3: &VJet<2>,
    yaw_d: f64,
) -> Result<(Matrix3<f64>, Vector3<f64>), ControlError> {
    let b1d = VJet::<2>::constant(Vector3::new(yaw_d.cos(), yaw_d.sin(), 0.0));
    let c = b3.cross(&b1d);
    if !(c.value().norm() > 1e-9) {
        return Err(ControlError::Singular("thrust axis along the heading"));
    }
    let b2 = c.mul_scalar(&c.norm().recip());
    let b1 = b2.cross(b3);
    let rc = Matrix3::from_columns(&[b1.value(), b2.value(), b3.value()]);
    let rc_dot = Matrix3::from_columns(&[b1.deriv(1), b2.deriv(1), b3.deriv(1)]);
    let w = rc.transpose() * rc_dot;
    Ok((rc, vee(&w)))
}

/// The geometric controller of [SLK13] (module docs). Stateless between updates.
#[derive(Clone, Debug)]
pub struct GeometricController {
    pub params: GeometricParams,
    last_t: Option<f64>,
}

impl GeometricController {
    pub fn new(params: GeometricParams) -> Self {
        GeometricController {
            params,
            last_t: None,
        }
    }

    /// The three loops for one measurement; inertial frame, SI units.
    fn law(&self, m: &Measurement, r: &TrajectoryPoint) -> Result<ControlOutput, ControlError> {
        let (model, k) = (&self.params.model, &self.params.gains);
        let (n, omega) = m.cable_state()?;
        // [SLK13]'s cable direction, quadrotor to load, and its rate (ṅ = ω × n).
        let q = -n;
        let q_dot = -omega.cross(&n);
        let e_x = m.load_position - r.p[0];
        let e_v = m.load_velocity - r.p[1];
        let ff = flat_feedforward(model, r);
        let mq_l = model.m_q * model.ell;

        // Load position loop ([SLK13] (27)-(28)):
        // A = -k_x e_x - k_v e_v + (m_Q + m_L)(a_d + g e3) + m_Q ℓ (q̇·q̇) q, here with -g e3.
        let a = -e_x * k.k_x - e_v * k.k_v
            + (r.p[2] - e3() * model.g) * (model.m_q + model.m_l)
            + q * (mq_l * q_dot.norm_squared());
        let a_norm = a.norm();
        if !(a_norm > 0.0) {
            return Err(ControlError::Singular("‖A‖ = 0"));
        }
        let q_c = -a / a_norm;
        let (q_c_dot, q_c_ddot) = (ff.q[1], ff.q[2]);

        // Cable direction loop on S² ([SLK13] (29)-(33)):
        // e_q = S(q)² q_c, e_q̇ = q̇ - (q_c × q̇_c) × q,
        // F_n = (A·q) q, F_pd = -k_q e_q - k_ω e_q̇,
        // F_ff = m_Q ℓ ⟨q, q_c × q̇_c⟩ (q × q̇) + m_Q ℓ (q_c × q̈_c) × q,  F = F_n - F_pd - F_ff.
        let e_q = q.cross(&q.cross(&q_c));
        let e_q_dot = q_dot - q_c.cross(&q_c_dot).cross(&q);
        let f_n = q * a.dot(&q);
        let f_pd = -e_q * k.k_q - e_q_dot * k.k_omega;
        let f_ff = q.cross(&q_dot) * (mq_l * q.dot(&q_c.cross(&q_c_dot)))
            + q_c.cross(&q_c_ddot).cross(&q) * mq_l;
        let f = f_n - f_pd - f_ff;
        let f_norm = f.norm();
        if !(f_norm > 0.0) {
            return Err(ControlError::Singular("‖F‖ = 0"));
        }

        // Attitude loop on SO(3), rate level (module docs). The thrust is along -r, so the
        // desired body z (down) axis is r_c = -F/‖F‖; its rate comes from the flat F_d.
        let r_c = -f / f_norm;
        let b3 = VJet::<2>::from_derivs(&[r_c, -ff.b3[1]]);
        let (rc, omega_c) = desired_attitude(&b3, self.params.yaw_d)?;
        let rt = m.attitude.transpose();
        let e = rc.transpose() * m.attitude - rt * rc;
        let e_r = vee(&e) * 0.5;
        let body_rates = rt * rc * omega_c - e_r * k.k_r;
        let r_axis = m.attitude * e3();
        let command = Command {
            // [SLK13]'s f = F·R e3 (up); here T = -Fᵀ r.
            thrust: -f.dot(&r_axis),
            body_rates,
        };
        if !(command.thrust.is_finite() && command.body_rates.iter().all(|v| v.is_finite())) {
            return Err(ControlError::Singular("non-finite command"));
        }
        Ok(ControlOutput {
            command,
            diagnostics: Diagnostics {
                e_p: e_x,
                e_v,
                n,
                omega,
                n_d: -q_c,
                law: LawTerms::Geometric(GeometricTerms {
                    load_force: a,
                    tension_demand: -a.dot(&q),
                    e_q,
                    e_q_dot,
                    thrust_vector: f,
                    r_c,
                    e_rot: e_r,
                }),
            },
        })
    }
}

impl Controller for GeometricController {
    fn update(
        &mut self,
        t: f64,
        m: &Measurement,
        reference: &TrajectoryPoint,
    ) -> Result<ControlOutput, ControlError> {
        check_inputs(t, m, reference)?;
        if let Some(previous) = self.last_t
            && t < previous
        {
            return Err(ControlError::TimeWentBackwards { previous, now: t });
        }
        let out = self.law(m, reference)?;
        self.last_t = Some(t);
        Ok(out)
    }

    fn reset(&mut self) {
        self.last_t = None;
    }

    fn name(&self) -> &'static str {
        "geometric"
    }

    /// Format 1: the time of the last update, if any.
    fn save_state(&self) -> Vec<u8> {
        let mut w = StateWriter::new(self.name(), 1);
        match self.last_t {
            None => w.u8(0),
            Some(t) => {
                w.u8(1);
                w.f64(t)
            }
        }
        w.finish()
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        let mut r = StateReader::new(bytes, self.name(), 1)?;
        let last_t = if r.flag("last update")? {
            Some(r.f64()?)
        } else {
            None
        };
        r.finish()?;
        self.last_t = last_t;
        Ok(())
    }

    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}
