//! The UDE-based backstepping controller of Sec. IV, as corrected in docs/control-law.md.
//!
//! Where each equation lives:
//! - [`UdeController::load_law`]: (13) `F_xd`, (10) `T_x`, the load UDE (14)
//!   `Δ̂_L = k_L (v_L + ϖ_L)`.
//! - [`UdeController::cable_law`]: `n_d`, `ω_d`, `e_ω`, `W` (from (18)), the cable UDE
//!   `Δ̂_C = k_C (S(n)ω + ϖ_C)`, `τ_x = W + Δ̂_C`, (7) `F_x`, `r_d`.
//! - [`UdeController::extend_load_states`], [`UdeController::cable_rates`]: the x-system (8)
//!   along which the law's derivatives are taken, and the UDE filter equations.
//! - [`UdeController::model_constants`]: the one place that decides which model that is
//!   (docs/control-law.md §4.3 disturbance-aware, with held constants `c_L`, `f_C`; disturbance-free; the
//!   paper's nominal one).
//! - [`UdeController::command`]: (6) `T = -F_xᵀ r` and (21) `ω_Q`.
//! - [`UdeFilters::advance`] (`filters.rs`): the four UDEs between updates (first-order hold on the measurement):
//!   the law's `Δ̂_L`, `Δ̂_C` (14), and the disturbance-aware model's constants `c_L`, `c_C`.
//!
//! - [`NumericalDerivatives`] (`numdiff.rs`): the `ude-numdiff` baseline's backward differences.
//!
//! Derivatives (`Ḟ_xd, F̈_xd, F⃛_xd, ω̇_d, ω̈_d, ṙ_d`) come from jets (see `jet.rs`): the law is
//! evaluated on jets of the model state, the state jets are extended by one order through the
//! model, and this repeats until `r_d` is known to first order. Every coefficient carried is
//! exact; none is estimated.

use crate::estimators::{CableLengthEstimate, LoadMassEstimate, VelocitySource};
use crate::jet::{Jet, VJet};
use crate::math::{e3, project_out, wrap_angle, yaw_of};
use crate::params::{
    CableFeedforward, CableLengthSource, DerivativeModel, Gains, LoadMassSource, ModelParams,
    UdeParams,
};
use crate::predictor::AttitudePredictor;
use crate::state::{StateReader, StateWriter};
use crate::trajectory::TrajectoryPoint;
use crate::types::{
    Command, ControlError, ControlOutput, Controller, Diagnostics, LawTerms, Measurement, UdeTerms,
    check_inputs,
};
use crate::velocity_observer::VelocityObserver;
use nalgebra::{Matrix3, Vector3};

mod filters;
mod numdiff;

pub use filters::UdeFilters;
use filters::varpi;
pub use numdiff::NumericalDerivatives;

/// Format of [`UdeController::save_state`]: 2 adds the cable-length and load-mass estimates.
const STATE_VERSION: u32 = 5;

/// Jets carry orders 0..=3 (`F⃛_xd` is the highest derivative the law needs).
pub const ORDERS: usize = 4;
type J = Jet<ORDERS>;
type V = VJet<ORDERS>;

/// How far each state jet must reach (docs/control-law.md §2, "What each term needs"):
/// `e_p, e_v, ϖ_L` to 3rd order (for `F⃛_xd`), `n` to 2nd (for `ω̈_d`), `ω, ϖ_C` to 1st (for `τ̇_x`).
const LEN_LOAD: usize = 4;
const LEN_N: usize = 3;
const LEN_OMEGA: usize = 2;
/// Outer passes of the jet recursion: 2 are needed (see [`UdeController::evaluate`]); a guard.
const MAX_PASSES: usize = 6;

/// The state the law is a function of: the x-system (2) and the two UDE filter states.
/// Inertial frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelState {
    /// `e_p = p_L - p_d` [m].
    pub e_p: Vector3<f64>,
    /// `e_v = v_L - ṗ_d` [m/s].
    pub e_v: Vector3<f64>,
    /// Cable direction `n` (unit, load to quadrotor).
    pub n: Vector3<f64>,
    /// Cable angular velocity `ω` [rad/s] (`ω ⊥ n`).
    pub omega: Vector3<f64>,
    /// Load UDE state `ϖ_L` [m/s].
    pub varpi_l: Vector3<f64>,
    /// Cable UDE state `ϖ_C` [rad/s].
    pub varpi_c: Vector3<f64>,
    /// Held constant `c_L` [m/s²] in the model's `ė_v` (docs/control-law.md §4.3; zero in the disturbance-free model).
    pub c_l: Vector3<f64>,
    /// Held constant `f_C = -c_C` [rad/s²] in the model's `ω̇ = S(n)τ_x + a_C + S(n) f_C`
    /// (docs/control-law.md §4.3; zero in the disturbance-free model).
    pub f_c: Vector3<f64>,
}

/// Jets of the model state, and the model's held constants.
#[derive(Clone, Copy, Debug)]
struct StateJets {
    e_p: V,
    e_v: V,
    n: V,
    omega: V,
    varpi_l: V,
    varpi_c: V,
    c_l: V,
    f_c: V,
}

/// The law's signals as jets in time: `deriv(k)` gives the exact k-th time derivative along
/// the model, for `k < len`.
#[derive(Clone, Copy, Debug)]
pub struct LawJets {
    /// `F_xd` (13) [N]; known to 3rd order.
    pub f_xd: V,
    /// `T_x = nᵀF_xd` (10) [N].
    pub t_x: J,
    /// `n_d = F_xd/‖F_xd‖`.
    pub n_d: V,
    /// `ω_d = ω_nd + k_n S(n) n_d` [rad/s]; known to 2nd order.
    pub omega_d: V,
    /// `e_ω = S(n)(ω - ω_d)` [rad/s].
    pub e_omega: V,
    /// `Δ̂_L` [m/s²].
    pub delta_l: V,
    /// `Δ̂_C` [rad/s²].
    pub delta_c: V,
    /// `τ_x = W + Δ̂_C` [rad/s²].
    pub tau_x: V,
    /// `F_x` (7) [N].
    pub f_x: V,
    /// `r_d = -F_x/‖F_x‖`; known to 1st order.
    pub r_d: V,
    /// The cable direction `n` and angular velocity `ω` along the model; known to 2nd and 1st
    /// order.
    pub n: V,
    pub omega: V,
    /// Passes of the jet recursion it took.
    pub passes: usize,
}

/// The load loop's signals as jets.
#[derive(Clone, Copy, Debug)]
struct LoadJets {
    f_xd: V,
    t_x: J,
    delta_l: V,
    /// `w = e_p + k_p e_v + k_2 e`.
    w: V,
    /// `v_L = e_v + ṗ_d`.
    v_l: V,
}

impl LoadJets {
    /// Nothing known yet: [`UdeController::load_law`] fills them in.
    fn unknown() -> Self {
        LoadJets {
            f_xd: V::unknown(),
            t_x: J::unknown(),
            delta_l: V::unknown(),
            w: V::unknown(),
            v_l: V::unknown(),
        }
    }
}

/// Jets of the reference: `ṗ_d`, `p̈_d` to 3rd order each.
#[derive(Clone, Copy, Debug)]
struct RefJets {
    v: V,
    a: V,
}

impl RefJets {
    fn new(r: &TrajectoryPoint) -> Self {
        RefJets {
            v: V::from_derivs(&r.p[1..5]),
            a: V::from_derivs(&r.p[2..6]),
        }
    }
}

/// The measured attitude-error parts of the lumped disturbances (the formulas below (8), with
/// `Π(r)F_x` as docs/control-law.md §3 corrects them): `a_L = -n nᵀ Π(r) F_x/(m_L + m_Q)` [m/s²] in the
/// load's and `a_C = -S(n) Π(r) F_x/(m_Q ℓ)` [rad/s²] in the cable's.
fn attitude_error_terms(
    n: &Vector3<f64>,
    r: &Vector3<f64>,
    f_x: &Vector3<f64>,
    m: &ModelParams,
) -> (Vector3<f64>, Vector3<f64>) {
    let pi_r_fx = project_out(r, f_x);
    let a_l = -n * n.dot(&pi_r_fx) / (m.m_l + m.m_q);
    let a_c = -n.cross(&pi_r_fx) / (m.m_q * m.ell);
    (a_l, a_c)
}

/// The UDE controller: the law of Sec. IV with both estimators, exact derivatives.
#[derive(Clone, Debug)]
pub struct UdeController {
    pub params: UdeParams,
    /// The gains in use ([`UdeParams::gains_in_use`]).
    gains: Gains,
    /// The model in use: the told one with the measured cable length where it is used.
    model: ModelParams,
    /// The cable length measured from the positions (`options.cable_length = measured`).
    cable_length: Option<CableLengthEstimate>,
    /// The load mass estimated online (`options.load_mass = estimated`), from the first update.
    load_mass: Option<LoadMassEstimate>,
    filters: Option<UdeFilters>,
    numerical: Option<NumericalDerivatives>,
    /// The attitude prediction (`options.attitude_prediction`, where a rate loop is declared).
    predictor: Option<AttitudePredictor>,
    /// The velocity observer (`options.velocity_estimate`, where a filter is declared).
    velocity_observer: Option<VelocityObserver>,
}

impl UdeController {
    pub fn new(params: UdeParams) -> Self {
        UdeController {
            gains: params.gains_in_use(),
            model: params.model,
            cable_length: None,
            load_mass: None,
            params,
            filters: None,
            numerical: None,
            predictor: None,
            velocity_observer: None,
        }
    }

    /// The UDE filter states, once the first update has initialised them.
    pub fn filters(&self) -> Option<&UdeFilters> {
        self.filters.as_ref()
    }

    /// The filters' evolving state as numbers (every field of [`UdeFilters`] but `t`, in
    /// declaration order: 12 vectors, 36 numbers), for a linearisation of the sampled loop
    /// (`qsls stability`); `None` before the first update.
    pub fn filter_vector(&self) -> Option<Vec<f64>> {
        let f = self.filters.as_ref()?;
        let mut x: Vec<f64> = f.vectors().iter().flat_map(|v| v.iter().copied()).collect();
        if let Some(e) = &self.cable_length {
            x.push(e.ell);
        }
        if let Some(e) = &self.load_mass {
            x.extend(e.to_vector());
        }
        if let Some(p) = &self.predictor {
            x.extend(p.to_vector());
        }
        if let Some(e) = &self.velocity_observer {
            x.extend(e.to_vector());
        }
        Some(x)
    }

    /// Numbers in [`UdeController::filter_vector`]: the filters', and `ℓ̂` where the cable
    /// length is measured.
    pub fn filter_vector_len(&self) -> usize {
        let o = &self.params.options;
        UdeFilters::LEN
            + (o.cable_length == CableLengthSource::Measured) as usize
            + o.load_mass.is_estimated() as usize * LoadMassEstimate::LEN
            + o.predictor_gains().is_some() as usize * AttitudePredictor::LEN
            + o.observer_cutoff_hz().is_some() as usize * VelocityObserver::LEN
    }

    /// Set the filters from [`UdeController::filter_vector`]'s numbers, as last updated at `t`.
    /// A measured `ℓ̂` is taken as warmed up and fresh at `t`.
    pub fn set_filter_vector(&mut self, t: f64, x: &[f64]) -> Result<(), String> {
        if x.len() != self.filter_vector_len() {
            return Err(format!(
                "UDE filter vector: {} numbers, expected {}",
                x.len(),
                self.filter_vector_len()
            ));
        }
        let o = &self.params.options;
        let mut rest = &x[UdeFilters::LEN..];
        self.cable_length = None;
        if o.cable_length == CableLengthSource::Measured {
            self.cable_length = Some(CableLengthEstimate {
                ell: rest[0],
                t,
                last_plausible_t: t,
                plausible_s: f64::INFINITY,
            });
            rest = &rest[1..];
        }
        self.load_mass = o
            .load_mass
            .is_estimated()
            .then(|| LoadMassEstimate::from_vector(t, rest));
        if o.load_mass.is_estimated() {
            rest = &rest[LoadMassEstimate::LEN..];
        }
        let tau_a = o.actuator_lag_s.unwrap_or(0.0);
        self.predictor = o
            .predictor_gains()
            .map(|k| AttitudePredictor::from_vector(t, rest, &k, tau_a));
        if self.predictor.is_some() {
            rest = &rest[AttitudePredictor::LEN..];
        }
        self.velocity_observer = o
            .observer_cutoff_hz()
            .map(|_| VelocityObserver::from_vector(t, rest));
        let v = |i: usize| Vector3::new(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
        self.filters = Some(UdeFilters::from_vectors(t, std::array::from_fn(v)));
        Ok(())
    }

    /// The `ude-numdiff` differentiator's states, once the first update has initialised them.
    pub fn numerical(&self) -> Option<&NumericalDerivatives> {
        self.numerical.as_ref()
    }

    /// Load loop (Sec. IV-A): (13) `F_xd`, (10) `T_x`, and (14) `Δ̂_L = k_L (v_L + ϖ_L)`, as
    /// far as the state jets `x` are known.
    ///
    /// Written one Taylor coefficient `i` at a time (the coefficient `i` of a sum is the sum of
    /// the coefficients `i`, of a product the Cauchy sum up to `i`): the load loop is evaluated
    /// each time its states gain a coefficient, and each call computes only the coefficients
    /// `load` does not have yet.
    fn load_law(&self, x: &StateJets, rf: &RefJets, load: &mut LoadJets) {
        let p = &self.params;
        let (k, m) = (&self.gains, &self.model);
        // e = k_p e_p + e_v, w = e_p + k_p e_v + k_2 e.
        for i in load.w.len..x.e_p.len.min(x.e_v.len) {
            let e = x.e_p.c[i] * k.k_p + x.e_v.c[i];
            load.w.c[i] = x.e_p.c[i] + x.e_v.c[i] * k.k_p + e * k.k_2;
            load.w.len = i + 1;
        }
        // v_L = e_v + ṗ_d;  (14) Δ̂_L = k_L (v_L + ϖ_L), a constant in the paper's nominal model.
        for i in load.v_l.len..x.e_v.len.min(rf.v.len) {
            load.v_l.c[i] = x.e_v.c[i] + rf.v.c[i];
            load.v_l.len = i + 1;
        }
        for i in load.delta_l.len..load.v_l.len.min(x.varpi_l.len) {
            load.delta_l.c[i] = (load.v_l.c[i] + x.varpi_l.c[i]) * k.k_l;
            load.delta_l.len = i + 1;
            if p.options.derivatives == DerivativeModel::PaperNominal {
                load.delta_l.len = ORDERS; // its higher coefficients stay zero
                break;
            }
        }
        // (13) F_xd = -m_L [w + g e3 - p̈_d + Δ̂_L].
        for i in load.f_xd.len..load.w.len.min(rf.a.len).min(load.delta_l.len) {
            let mut sum = load.w.c[i] - rf.a.c[i] + load.delta_l.c[i];
            if i == 0 {
                sum += e3() * m.g;
            }
            load.f_xd.c[i] = sum * (-m.m_l);
            load.f_xd.len = i + 1;
        }
        // (10) T_x = nᵀF_xd.
        for i in load.t_x.len..x.n.len.min(load.f_xd.len) {
            load.t_x.c[i] = x.n.dot_coefficient(&load.f_xd, i);
            load.t_x.len = i + 1;
        }
    }

    /// Cable and thrust-direction loops (Sec. IV-B, IV-C) on jets, given the load loop's output.
    fn cable_law(
        &self,
        x: &StateJets,
        load: &LoadJets,
        passes: usize,
        omega_d_rate: Option<&mut dyn FnMut(&Vector3<f64>) -> Vector3<f64>>,
    ) -> LawJets {
        let p = &self.params;
        let (k, m) = (&self.gains, &self.model);
        let LoadJets {
            f_xd, t_x, delta_l, ..
        } = *load;
        // n_d = F_xd/‖F_xd‖, ω_nd = S(n_d)Ḟ_xd/‖F_xd‖, ω_d = ω_nd + k_n S(n) n_d, e_ω = S(n)(ω - ω_d).
        let inv_norm = f_xd.norm().recip();
        let n_d = f_xd.mul_scalar(&inv_norm);
        let omega_nd = n_d.cross(&f_xd.d()).mul_scalar(&inv_norm);
        let omega_d = omega_nd + x.n.cross(&n_d) * k.k_n;
        let dw = x.omega - omega_d;
        let e_omega = x.n.cross(&dw);
        // W = S(ṅ)(ω - ω_d) - S(n) ω̇_d + c n_d + k_ω e_ω  (c = 1 from (17), or k_n as (20)).
        let c_ff = match p.options.cable_feedforward {
            CableFeedforward::Unit => 1.0,
            CableFeedforward::KN => k.k_n,
        };
        // ω̇_d: along the model (jets), or numerically differentiated (the ude-numdiff baseline)
        let omega_d_dot = match omega_d_rate {
            Some(rate) => V::value_only(rate(&omega_d.value())),
            None => omega_d.d(),
        };
        let big_w = x.n.d().cross(&dw) - x.n.cross(&omega_d_dot) + n_d * c_ff + e_omega * k.k_omega;
        // Cable UDE: Δ̂_C = k_C (S(n)ω + ϖ_C);  τ_x = W + Δ̂_C.
        let mut delta_c = (x.n.cross(&x.omega) + x.varpi_c) * k.k_c;
        if p.options.derivatives == DerivativeModel::PaperNominal {
            delta_c = V::constant(delta_c.value());
        }
        let tau_x = big_w + delta_c;
        // (7) F_x = ((m_Q+m_L)/m_L T_x - m_Q ℓ ‖ω‖²) n + m_Q ℓ Π(n) τ_x.
        let mql = m.m_q * m.ell;
        let along = t_x * ((m.m_q + m.m_l) / m.m_l) - x.omega.norm_squared() * mql;
        let f_x = x.n.mul_scalar(&along) + tau_x.project_out_of(&x.n) * mql;
        // r_d = -F_x/‖F_x‖ (Sec. IV-C).
        let r_d = -f_x.mul_scalar(&f_x.norm().recip());
        LawJets {
            f_xd,
            t_x,
            n_d,
            omega_d,
            e_omega,
            delta_l,
            delta_c,
            tau_x,
            f_x,
            r_d,
            n: x.n,
            omega: x.omega,
            passes,
        }
    }

    /// Load-state rates along the model, and the load states extended by them as far as
    /// `load` allows (`x(t) = x0`, `ẋ = rate`: coefficient `i + 1` of `x` is coefficient `i` of
    /// the rate over `i + 1`). Returns whether any state gained a coefficient.
    ///
    /// `ė_p = e_v`, `ė_v = T_x n/m_L + g e3 - p̈_d + c_L` ((8) with the unknown part of `Δ_Lx`
    /// held at `c_L`, docs/control-law.md §4.3; `c_L = 0` in the disturbance-free model's),
    /// `ϖ̇_L = -k_L ϖ_L - k_L v_L - F_xd/m_L - g e3`.
    /// Paper's nominal model instead: `ė_v = -w`.
    fn extend_load_states(&self, x: &mut StateJets, load: &LoadJets, rf: &RefJets) -> bool {
        let p = &self.params;
        let (k, m) = (&self.gains, &self.model);
        let nominal = p.options.derivatives == DerivativeModel::PaperNominal;
        // coefficient i of ė_v, known for i < e_v_dot_len
        let e_v_dot = |x: &StateJets, i: usize| {
            if nominal {
                return load.w.c[i] * -1.0;
            }
            let mut rate =
                x.n.mul_scalar_coefficient(&load.t_x, i) * (1.0 / m.m_l) - rf.a.c[i] + x.c_l.c[i];
            if i == 0 {
                rate += e3() * m.g;
            }
            rate
        };
        let e_v_dot_len = if nominal {
            load.w.len
        } else {
            x.n.len.min(load.t_x.len).min(rf.a.len).min(x.c_l.len)
        };
        // coefficient i of ϖ̇_L, known for i < varpi_l_dot_len
        let varpi_l_dot = |x: &StateJets, i: usize| {
            let mut rate =
                x.varpi_l.c[i] * (-k.k_l) - load.v_l.c[i] * k.k_l - load.f_xd.c[i] * (1.0 / m.m_l);
            if i == 0 {
                rate += -e3() * m.g;
            }
            rate
        };
        let varpi_l_dot_len = x.varpi_l.len.min(load.v_l.len).min(load.f_xd.len);
        // every rate is taken on the states as they are (each reads coefficients below the
        // ones written here)
        let lens = [x.e_p.len, x.e_v.len, x.varpi_l.len];
        let new_lens = [x.e_v.len, e_v_dot_len, varpi_l_dot_len].map(|r| (r + 1).min(LEN_LOAD));
        for i in lens[0]..new_lens[0] {
            x.e_p.c[i] = x.e_v.c[i - 1] / i as f64;
        }
        for i in lens[1]..new_lens[1] {
            x.e_v.c[i] = e_v_dot(x, i - 1) / i as f64;
        }
        for i in lens[2]..new_lens[2] {
            x.varpi_l.c[i] = varpi_l_dot(x, i - 1) / i as f64;
        }
        (x.e_p.len, x.e_v.len, x.varpi_l.len) = (new_lens[0], new_lens[1], new_lens[2]);
        new_lens != lens
    }

    /// Cable-state rates along the model: `ω̇ = S(n) τ_x + a_C + S(n) f_C` with
    /// `a_C = -S(n) Π(r) F_x/(m_Q ℓ)` held at its measured value and `f_C` the held constant of
    /// docs/control-law.md §4.3 (`f_C` is held, not `S(n) f_C`: that keeps the model's `ω ⊥ n`),
    /// `ϖ̇_C = -k_C ϖ_C - k_C S(n)ω - S(ṅ)ω + Π(n) τ_x`.
    /// Paper's nominal model instead: `ω̇ = S(n)(τ_x - Δ̂_C)`.
    fn cable_rates(&self, x: &StateJets, law: &LawJets, r: &Vector3<f64>) -> (V, V) {
        let p = &self.params;
        let (k, m) = (&self.gains, &self.model);
        let omega_dot = match p.options.derivatives {
            DerivativeModel::DisturbanceAware
            | DerivativeModel::DisturbanceFree
            | DerivativeModel::Numerical => {
                let a_c = if law.f_x.len > 0 {
                    let (_, a_c) = attitude_error_terms(&x.n.value(), r, &law.f_x.value(), m);
                    V::constant(a_c)
                } else {
                    V::unknown()
                };
                x.n.cross(&(law.tau_x + x.f_c)) + a_c
            }
            DerivativeModel::PaperNominal => x.n.cross(&(law.tau_x - law.delta_c)),
        };
        let varpi_c_dot =
            x.varpi_c * (-k.k_c) - x.n.cross(&x.omega) * k.k_c - x.n.d().cross(&x.omega)
                + law.tau_x.project_out_of(&x.n);
        (omega_dot, varpi_c_dot)
    }

    /// Evaluate the law and all its derivatives at a model state. `r = R e3` is the measured
    /// thrust axis (it enters only the held attitude-error term `a_C`).
    ///
    /// Each outer pass first extends `n` one order beyond `ω` (`ṅ = S(ω)n`), then the load
    /// states (`e_p, e_v, ϖ_L`) as far as that `n` allows, then evaluates the cable loop and
    /// extends `ω, ϖ_C` by one order. Two outer passes reach `ṙ_d`: the first, on the measured
    /// `ω` alone, knows `ṅ`, takes `e_p` and `ϖ_L` to their 3rd derivative and `e_v` to its 2nd,
    /// and gives `τ_x`, hence `ω̇`; the second knows `n̈`, takes `e_v` to its 3rd derivative, and
    /// gives `ṙ_d`. (Every coefficient is the same whatever the order of the passes: a
    /// coefficient depends only on lower ones.)
    pub fn evaluate(
        &self,
        x0: &ModelState,
        reference: &TrajectoryPoint,
        r: &Vector3<f64>,
    ) -> LawJets {
        let rf = RefJets::new(reference);
        let mut x = StateJets {
            e_p: V::value_only(x0.e_p),
            e_v: V::value_only(x0.e_v),
            n: V::value_only(x0.n),
            omega: V::value_only(x0.omega),
            varpi_l: V::value_only(x0.varpi_l),
            varpi_c: V::value_only(x0.varpi_c),
            c_l: V::constant(x0.c_l),
            f_c: V::constant(x0.f_c),
        };
        let mut load = LoadJets::unknown();
        let mut passes = 0;
        loop {
            passes += 1;
            // ṅ = S(ω)n: `n` reaches one order beyond `ω` (at the first pass through the
            // measured `ω`, so the load loop sees `ṅ` from the start).
            while x.n.len < (x.omega.len + 1).min(LEN_N) {
                x.n = V::integrate(x0.n, &x.omega.cross(&x.n), LEN_N);
            }
            // the load loop and its states, one Taylor coefficient a round, as far as `n` allows
            loop {
                self.load_law(&x, &rf, &mut load);
                if !self.extend_load_states(&mut x, &load, &rf) {
                    break;
                }
            }
            let law = self.cable_law(&x, &load, passes, None);
            if (law.r_d.len >= 2 && law.f_xd.len >= LEN_LOAD) || passes >= MAX_PASSES {
                return law;
            }
            let (omega_dot, varpi_c_dot) = self.cable_rates(&x, &law, r);
            x.omega = V::integrate(x0.omega, &omega_dot, LEN_OMEGA);
            x.varpi_c = V::integrate(x0.varpi_c, &varpi_c_dot, LEN_OMEGA);
        }
    }

    /// The law with `Ḟ_xd`, `ω̇_d`, `ṙ_d` differentiated numerically from their samples (the
    /// ude-numdiff baseline); the same law functions, values only. Returns the new differentiator.
    fn evaluate_numerical(
        &self,
        x0: &ModelState,
        reference: &TrajectoryPoint,
        t: f64,
    ) -> (LawJets, NumericalDerivatives) {
        let rf = RefJets::new(reference);
        let value = V::value_only;
        let x = StateJets {
            e_p: value(x0.e_p),
            e_v: value(x0.e_v),
            // ṅ = S(ω) n is measured
            n: V::integrate(x0.n, &value(x0.omega.cross(&x0.n)), LEN_N),
            omega: value(x0.omega),
            varpi_l: value(x0.varpi_l),
            varpi_c: value(x0.varpi_c),
            c_l: V::constant(x0.c_l),
            f_c: V::constant(x0.f_c),
        };
        let cutoff = self.params.options.numdiff_cutoff_hz;
        let prev = self.numerical;
        let mut next = NumericalDerivatives {
            t,
            values: [Vector3::zeros(); 3],
            rates: [Vector3::zeros(); 3],
            seen: [0; 3],
        };
        let mut load = LoadJets::unknown();
        self.load_law(&x, &rf, &mut load);
        let f_xd = load.f_xd.value();
        let f_xd_dot = NumericalDerivatives::rate(&prev, &mut next, 0, t, f_xd, cutoff);
        load.f_xd = V::from_derivs(&[f_xd, f_xd_dot]);
        let mut omega_d_rate =
            |w: &Vector3<f64>| NumericalDerivatives::rate(&prev, &mut next, 1, t, *w, cutoff);
        let mut law = self.cable_law(&x, &load, 1, Some(&mut omega_d_rate));
        let r_d = law.r_d.value();
        let r_d_dot = NumericalDerivatives::rate(&prev, &mut next, 2, t, r_d, cutoff);
        law.r_d = V::from_derivs(&[r_d, r_d_dot]);
        (law, next)
    }

    /// (6) and (21): thrust and body rates from the law's `F_x` and `r_d`.
    pub fn command(&self, law: &LawJets, attitude: &Matrix3<f64>) -> Command {
        let k = &self.gains;
        let r = attitude * e3();
        let r_d = law.r_d.value();
        let r_d_dot = law.r_d.deriv(1);
        let rt = attitude.transpose();
        // ω_Q = Π(e3)[Rᵀ S(r_d) ṙ_d + k_ωQ S(e3) Rᵀ r_d] - k_ψ wrap(ψ - ψ_d) e3
        let mut body_rates = rt * r_d.cross(&r_d_dot) + e3().cross(&(rt * r_d)) * k.k_omega_q;
        body_rates.z = 0.0;
        body_rates.z -= k.k_psi * wrap_angle(yaw_of(attitude) - self.params.yaw_d);
        Command {
            thrust: -law.f_x.value().dot(&r),
            body_rates,
        }
    }

    /// The held constants `(c_L, f_C)` of the model the derivatives follow: the one place that
    /// decides it. Disturbance-aware (docs/control-law.md §4.3): `c_L` and `f_C = -c_C` from their own UDEs;
    /// every other model: zero (the paper's nominal model does not use them).
    pub fn model_constants(&self, filters: &UdeFilters) -> (Vector3<f64>, Vector3<f64>) {
        match self.params.options.derivatives {
            DerivativeModel::DisturbanceAware => (filters.c_l, -filters.c_c),
            DerivativeModel::DisturbanceFree
            | DerivativeModel::PaperNominal
            | DerivativeModel::Numerical => (Vector3::zeros(), Vector3::zeros()),
        }
    }

    /// The model state the law sees for a measurement, its cable state `(n, ω)`
    /// ([`Measurement::cable_state`]), and given filter states.
    fn model_state(
        &self,
        m: &Measurement,
        (n, omega): (Vector3<f64>, Vector3<f64>),
        reference: &TrajectoryPoint,
        filters: &UdeFilters,
    ) -> ModelState {
        let k = &self.gains;
        let (c_l, f_c) = self.model_constants(filters);
        ModelState {
            e_p: m.load_position - reference.p[0],
            e_v: m.load_velocity - reference.p[1],
            n,
            omega,
            varpi_l: varpi(&filters.delta_l, &filters.y_l, k.k_l),
            varpi_c: varpi(&filters.delta_c, &filters.y_c, k.k_c),
            c_l,
            f_c,
        }
    }
}

/// §10, the handover: the load-mass estimate moving from `m̂` (`before`) to `m_l` [kg],
/// handed over to the load's two UDEs (`model`: the believed `m_Q`, `g`). The thrust the law commands scales with `m_Q + m̂`
/// (input transform (7): `T_x ∝ m̂`, `F_x ∝ (m_Q + m̂)/m̂ · T_x`), so the load's acceleration
/// along the commanded specific force `f = F_xd/m̂ = a_L - g e3` scales by
/// `(m_Q + m̂)/(m_Q + m_L)`, and the lumped disturbances `Δ_L` (16) and the aware model's `c_L`
/// (§4.3) move by `∂Δ_L/∂m̂ δ = f δ/(m_Q + m̂)` when `m̂` moves by `δ`: both estimates are moved
/// by as much, so that the command is continuous (to first order in `δ`) instead of a step the
/// UDEs must take up at their bandwidth.
/// An estimate whose bandwidth is 0 (the `nominal` law's, `k_X = 0`) is no estimator: it is
/// left at 0, and the command steps as without the handover.
fn hand_over_mass(
    filters: &mut UdeFilters,
    gains: &Gains,
    model: &ModelParams,
    before: f64,
    m_l: f64,
) {
    let dm = m_l - before;
    if !(dm != 0.0 && dm.is_finite()) {
        return;
    }
    let shift = (filters.a_l - e3() * model.g) * (dm / (model.m_q + before));
    if gains.k_l > 0.0 {
        filters.delta_l += shift;
    }
    if gains.k_x > 0.0 {
        filters.c_l += shift;
    }
}

/// §13, strikes: the jump the velocity observer took this sample (`jumps`: the load's and the
/// quadrotor's velocity changes beyond its filter's gain [m/s]) is a jump of the state (a
/// strike's impulse, over), not a disturbance that lasts: the UDEs' measured signals `y_L = v_L`
/// and `y_C = S(n)ω` at the last update are moved by the jump, so that their increments over
/// the sample, which the filters take in (§5), exclude it. `m` carries the observed velocities.
fn keep_jumps_out_of_udes(filters: &mut UdeFilters, m: &Measurement, jumps: [Vector3<f64>; 2]) {
    if jumps == [Vector3::zeros(); 2] {
        return;
    }
    let mut before = *m;
    before.load_velocity -= jumps[0];
    before.quad_velocity -= jumps[1];
    if let (Ok((n1, w1)), Ok((n0, w0))) = (m.cable_state(), before.cable_state()) {
        filters.y_l += jumps[0];
        filters.y_c += n1.cross(&w1) - n0.cross(&w0);
    }
}

/// The steps of [`UdeController::update`], in order.
impl UdeController {
    /// The update with the model in use set: measure the cable, advance the UDEs, evaluate the
    /// law (13)-(21), check it is defined, hold the model accelerations for the next step.
    fn update_law(
        &mut self,
        t: f64,
        m: &Measurement,
        reference: &TrajectoryPoint,
    ) -> Result<ControlOutput, ControlError> {
        let (n, omega) = m.cable_state()?;
        let filters = self.filters_at(t, &m.load_velocity, &n.cross(&omega))?;
        let x = self.model_state(m, (n, omega), reference, &filters);
        let r = m.attitude * e3();
        let (law, numerical) = self.law_at(&x, reference, &r, t);
        let command = self.command(&law, &m.attitude);
        Self::check_defined(&law, &command)?;
        self.filters = Some(self.hold_model_accelerations(filters, &law, &n, &omega, &r));
        self.numerical = numerical;
        Ok(ControlOutput {
            command,
            diagnostics: Self::diagnostics(&x, &law, &r),
        })
    }

    /// The UDE filters advanced to `t` with the new measurements (started at the first update:
    /// `ϖ_L(0) = -v_L(0)`, `ϖ_C(0) = -S(n(0)) ω(0)`, every estimate zero).
    fn filters_at(
        &self,
        t: f64,
        v_l: &Vector3<f64>,
        y_c: &Vector3<f64>,
    ) -> Result<UdeFilters, ControlError> {
        match &self.filters {
            Some(f) if t < f.t => Err(ControlError::TimeWentBackwards {
                previous: f.t,
                now: t,
            }),
            Some(f) => Ok(f.advance(t, v_l, y_c, &self.gains)),
            None => Ok(UdeFilters::start(t, v_l, y_c)),
        }
    }

    /// The law's jets, along the derivative model the options name, and for `ude-numdiff` the
    /// differentiator's next state.
    fn law_at(
        &self,
        x: &ModelState,
        reference: &TrajectoryPoint,
        r: &Vector3<f64>,
        t: f64,
    ) -> (LawJets, Option<NumericalDerivatives>) {
        if self.params.options.derivatives == DerivativeModel::Numerical {
            let (law, nd) = self.evaluate_numerical(x, reference, t);
            (law, Some(nd))
        } else {
            (self.evaluate(x, reference, r), None)
        }
    }

    /// An error where the law is undefined (a zero force) or the command not finite.
    fn check_defined(law: &LawJets, command: &Command) -> Result<(), ControlError> {
        if !(law.f_xd.value().norm() > 0.0) {
            return Err(ControlError::Singular("‖F_xd‖ = 0"));
        }
        if !(law.f_x.value().norm() > 0.0) {
            return Err(ControlError::Singular("‖F_x‖ = 0"));
        }
        if !(command.thrust.is_finite() && command.body_rates.iter().all(|v| v.is_finite())) {
            return Err(ControlError::Singular("non-finite command"));
        }
        Ok(())
    }

    /// The filters with the UDEs' model accelerations `a` (and, for the two filters of the
    /// disturbance-aware model, their rates), held until the next update ([`UdeFilters`]).
    fn hold_model_accelerations(
        &self,
        filters: UdeFilters,
        law: &LawJets,
        n: &Vector3<f64>,
        omega: &Vector3<f64>,
        r: &Vector3<f64>,
    ) -> UdeFilters {
        let model = &self.model;
        let tau_x = law.tau_x.value();
        let (a_l_att, a_c_att) = attitude_error_terms(n, r, &law.f_x.value(), model);
        let mut next = filters;
        next.a_l = law.f_xd.value() / model.m_l + e3() * model.g;
        next.a_c = omega.cross(n).cross(omega) - project_out(n, &tau_x);
        next.a_x = n * (law.t_x.value() / model.m_l) + e3() * model.g + a_l_att;
        // Their rates along the model, where a_L and a_C are held: d/dt (T_x n)/m_L and
        // d/dt (S(ṅ)ω - Π(n)τ_x + S(n)a_C). (The ude-numdiff law's jets do not reach them; it
        // does not use these filters.)
        let a_y_jet = law.n.d().cross(&law.omega) - law.tau_x.project_out_of(&law.n)
            + law.n.cross(&V::constant(a_c_att));
        let finite_or_zero = |v: Vector3<f64>| {
            if v.iter().all(|x| x.is_finite()) {
                v
            } else {
                Vector3::zeros()
            }
        };
        next.a_x_rate =
            finite_or_zero((n * law.t_x.deriv(1) + law.n.deriv(1) * law.t_x.value()) / model.m_l);
        next.a_y_rate = finite_or_zero(a_y_jet.deriv(1));
        next.a_y = next.a_c + n.cross(&a_c_att);
        next
    }

    /// The load's and the quadrotor's accelerations as the law estimates them after an update,
    /// for the velocity observer (§13, [`VelocityObserver`]), world frame [m/s²]: the
    /// disturbance-aware model's `a_L = a_X + c_L`, `a_Q = a_L - ℓ(a_Y + c_C)`; with the other
    /// models the UDEs' `a_L = F_xd/m_L + g e3 + Δ̂_L`, `a_Q = a_L - ℓ(a_C + Δ̂_C)`.
    fn estimated_accelerations(&self) -> (Vector3<f64>, Vector3<f64>) {
        let Some(f) = &self.filters else {
            return (Vector3::zeros(), Vector3::zeros());
        };
        let (a_l, y_c_rate) = match self.params.options.derivatives {
            DerivativeModel::DisturbanceAware => (f.a_x + f.c_l, f.a_y + f.c_c),
            _ => (f.a_l + f.delta_l, f.a_c + f.delta_c),
        };
        (a_l, a_l - y_c_rate * self.model.ell)
    }

    /// What the update computed, for logs and plots.
    fn diagnostics(x: &ModelState, law: &LawJets, r: &Vector3<f64>) -> Diagnostics {
        Diagnostics {
            e_p: x.e_p,
            e_v: x.e_v,
            n: x.n,
            omega: x.omega,
            n_d: law.n_d.value(),
            law: LawTerms::Ude(UdeTerms {
                e_omega: law.e_omega.value(),
                e_r: r - law.r_d.value(),
                delta_l_hat: law.delta_l.value(),
                delta_c_hat: law.delta_c.value(),
                f_xd: law.f_xd.value(),
                t_x: law.t_x.value(),
                tau_x: law.tau_x.value(),
                f_x: law.f_x.value(),
                r_d: law.r_d.value(),
                // filled in by `update`, which knows where ℓ came from
                ell: f64::NAN,
                ell_measured: false,
                m_l: f64::NAN,
                mass_excitation: 0.0,
            }),
        }
    }
}

impl Controller for UdeController {
    /// Measure the cable, advance the UDEs, evaluate the law (13)-(21), check it is defined,
    /// hold the model accelerations for the next step. On error the state is unchanged.
    fn update(
        &mut self,
        t: f64,
        m: &Measurement,
        reference: &TrajectoryPoint,
    ) -> Result<ControlOutput, ControlError> {
        check_inputs(t, m, reference)?;
        // §9: the cable length the law uses now
        let told_model = self.params.model;
        let told = told_model.ell;
        let cable_length = match self.params.options.cable_length {
            CableLengthSource::Told => None,
            CableLengthSource::Measured => Some(
                self.cable_length
                    .unwrap_or_else(|| CableLengthEstimate::start(t, told))
                    .advance(t, m, told),
            ),
        };
        let (ell, ell_measured) = cable_length.map_or((told, false), |e| e.in_use(told));
        // §10: the load mass the law uses now (estimated from the second update on)
        let o = &self.params.options;
        let tau_a = o.actuator_lag_s.unwrap_or(0.0);
        let estimate_mass = o.load_mass.is_estimated();
        let velocities = match o.velocity_cutoff_hz {
            Some(f) if f > 0.0 => VelocitySource::Differenced { cutoff_hz: f },
            _ => VelocitySource::True,
        };
        let told3 = (told_model.g, told_model.m_q, told_model.m_l);
        let load_mass = self
            .load_mass
            .filter(|_| estimate_mass)
            .map(|e| e.advance(t, m, &reference.p[2], told3, tau_a, velocities));
        let m_l = load_mass.map_or(told_model.m_l, |e| e.m_l);
        let previous_model = self.model;
        let previous_filters = self.filters;
        if let (LoadMassSource::Estimated, Some(f), Some(e)) =
            (o.load_mass, self.filters.as_mut(), &self.load_mass)
        {
            hand_over_mass(f, &self.gains, &told_model, e.m_l, m_l);
        }
        self.model = ModelParams {
            ell,
            m_l,
            ..told_model
        };
        // §12: the attitude the held commands will reach
        let predictor = o.predictor_gains().map(|k| {
            self.predictor
                .unwrap_or_else(|| AttitudePredictor::start(t))
                .advance(t, &k, tau_a)
        });
        // §13: the velocities without the filter's lag
        let positions = (m.load_position, m.quad_position);
        let observed = o
            .observer_cutoff_hz()
            .map(|f| match &self.velocity_observer {
                Some(e) => e.advance_with_jumps(t, positions, f, o.velocity_jump_m),
                None => (
                    VelocityObserver::start(
                        t,
                        positions,
                        (m.load_velocity, m.quad_velocity),
                        o.velocity_jump_m,
                    ),
                    [Vector3::zeros(); 2],
                ),
            });
        let observer = observed.map(|(e, _)| e);
        let mut m_law = *m;
        if let Some(p) = &predictor {
            m_law.attitude = p.predicted(&m.attitude);
        }
        if let Some((e, jumps)) = &observed {
            (m_law.load_velocity, m_law.quad_velocity) = (e.v_l, e.v_q);
            if let (true, Some(f)) = (o.jumps_out_of_udes(), self.filters.as_mut()) {
                keep_jumps_out_of_udes(f, &m_law, *jumps);
            }
        }
        match self.update_law(t, &m_law, reference) {
            Ok(mut out) => {
                self.velocity_observer = observer.map(|mut e| {
                    let (a_l, a_q) = self.estimated_accelerations();
                    e.hold(a_l, a_q);
                    e
                });
                self.cable_length = cable_length;
                self.predictor = predictor.map(|mut p| {
                    p.u = out.command.body_rates;
                    p
                });
                let thrust = out.command.thrust;
                self.load_mass = estimate_mass.then(|| {
                    let mut e =
                        load_mass.unwrap_or_else(|| LoadMassEstimate::start(t, m_l, m, thrust));
                    e.hold_thrust(thrust);
                    e
                });
                if let LawTerms::Ude(u) = &mut out.diagnostics.law {
                    (u.ell, u.ell_measured) = (ell, ell_measured);
                    u.m_l = m_l;
                    u.mass_excitation = load_mass.map_or(0.0, |e| e.excitation);
                }
                Ok(out)
            }
            Err(e) => {
                self.model = previous_model;
                self.filters = previous_filters;
                Err(e)
            }
        }
    }

    fn reset(&mut self) {
        self.filters = None;
        self.numerical = None;
        self.cable_length = None;
        self.load_mass = None;
        self.predictor = None;
        self.velocity_observer = None;
        self.model = self.params.model;
    }

    fn name(&self) -> &'static str {
        "ude"
    }

    /// Format 5 (formats 1 to 4 are refused): the four UDE filters (`t`, `Δ̂_L`, `Δ̂_C`, `y_L`, `y_C`,
    /// `a_L`, `a_C`, `c_L`, `c_C`, `a_X`, `a_Y`, and the rates of `a_X`, `a_Y`), then the
    /// numerical differentiator (`t`, the last samples of `F_xd`, `ω_d`, `r_d`, their filtered
    /// rates, the valid samples seen of each), then the cable-length estimate (`ℓ̂`, `t`, the
    /// last plausible sample's `t`, the plausible time), then the load-mass estimate (`t`, then
    /// `LoadMassEstimate::to_vector`), then the attitude predictor (`t`, then
    /// `AttitudePredictor::to_vector`), then the velocity observer (`t`, then
    /// `VelocityObserver::to_vector`), each after a presence flag.
    fn save_state(&self) -> Vec<u8> {
        let mut w = StateWriter::new(self.name(), STATE_VERSION);
        match &self.filters {
            None => w.u8(0),
            Some(f) => {
                w.u8(1);
                w.f64(f.t);
                for v in f.vectors() {
                    w.v3(&v);
                }
            }
        }
        match &self.numerical {
            None => w.u8(0),
            Some(n) => {
                w.u8(1);
                w.f64(n.t);
                for v in n.values.iter().chain(n.rates.iter()) {
                    w.v3(v);
                }
                for s in n.seen {
                    w.u8(s);
                }
            }
        }
        match &self.cable_length {
            None => w.u8(0),
            Some(e) => {
                w.u8(1);
                for v in [e.ell, e.t, e.last_plausible_t, e.plausible_s] {
                    w.f64(v);
                }
            }
        }
        w.timed(self.load_mass.as_ref().map(|e| (e.t, e.to_vector())));
        w.timed(self.predictor.as_ref().map(|p| (p.t, p.to_vector())));
        w.timed(
            self.velocity_observer
                .as_ref()
                .map(|e| (e.t, e.to_vector())),
        );
        w.finish()
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        let mut r = StateReader::new(bytes, self.name(), STATE_VERSION)?;
        let filters = if r.flag("UDE filters")? {
            let t = r.f64()?;
            let mut v = [Vector3::zeros(); 12];
            for x in v.iter_mut() {
                *x = r.v3()?;
            }
            Some(UdeFilters::from_vectors(t, v))
        } else {
            None
        };
        let numerical = if r.flag("differentiator")? {
            Some(NumericalDerivatives {
                t: r.f64()?,
                values: [r.v3()?, r.v3()?, r.v3()?],
                rates: [r.v3()?, r.v3()?, r.v3()?],
                seen: [r.u8()?, r.u8()?, r.u8()?],
            })
        } else {
            None
        };
        let cable_length = if r.flag("cable-length estimate")? {
            Some(CableLengthEstimate {
                ell: r.f64()?,
                t: r.f64()?,
                last_plausible_t: r.f64()?,
                plausible_s: r.f64()?,
            })
        } else {
            None
        };
        let load_mass = r
            .timed::<{ LoadMassEstimate::LEN }>("load-mass estimate")?
            .map(|(t, x)| LoadMassEstimate::from_vector(t, &x));
        let o = &self.params.options;
        let predictor = match r.timed::<{ AttitudePredictor::LEN }>("attitude predictor")? {
            None => None,
            Some((t, x)) => {
                let k = o
                    .predictor_gains()
                    .ok_or("the state has an attitude predictor, this law has none")?;
                let tau_a = o.actuator_lag_s.unwrap_or(0.0);
                Some(AttitudePredictor::from_vector(t, &x, &k, tau_a))
            }
        };
        let velocity_observer = match r.timed::<{ VelocityObserver::LEN }>("velocity observer")? {
            None => None,
            Some(_) if o.observer_cutoff_hz().is_none() => {
                return Err("the state has a velocity observer, this law has none".into());
            }
            Some((t, x)) => Some(VelocityObserver::from_vector(t, &x)),
        };
        r.finish()?;
        (self.filters, self.numerical) = (filters, numerical);
        (self.cable_length, self.load_mass) = (cable_length, load_mass);
        (self.predictor, self.velocity_observer) = (predictor, velocity_observer);
        Ok(())
    }

    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    //! The handover of docs/control-law.md §10: where the load-mass estimate moves by `δ`, the
    //! law moves the load's two UDE estimates by `f δ/(m_Q + m̂)`, so that its thrust does not
    //! step with the estimate; without it the thrust steps by about `δ ‖f‖` (the input
    //! transform (7) scales the thrust with `m_Q + m̂`).
    use super::*;
    use crate::math::exp_so3;
    use crate::trajectory::{ConstantSpeed, Trajectory, Viviani};

    /// A measurement that moves (so every filter has state).
    fn measurement(t: f64) -> Measurement {
        let p_l = Vector3::new(0.5 - 0.1 * t, 0.02 * t.sin(), -1.0 + 0.01 * t);
        let n = Vector3::new(0.05 * (2.0 * t).sin(), 0.03 * t.cos(), -1.0).normalize();
        Measurement {
            load_position: p_l,
            load_velocity: Vector3::new(-0.1, 0.02 * t.cos(), 0.01),
            quad_position: p_l + n * 0.6,
            quad_velocity: Vector3::new(-0.1 + 0.06 * (2.0 * t).cos(), 0.0, 0.01),
            attitude: exp_so3(&Vector3::new(0.02 * t.sin(), -0.01, 0.1 * t)),
        }
    }

    /// The thrust at the update after 300 (1 kHz) [N]: as it was, and with the mass estimate
    /// stepped by `dm` [kg] just before it, without and with that step handed over.
    fn thrusts_with_a_mass_step(dm: f64) -> [f64; 3] {
        let traj = ConstantSpeed::new(Viviani, 0.5, Vector3::zeros());
        let mut c = UdeController::new(UdeParams::default());
        let mut t = 0.0;
        for i in 0..300 {
            t = i as f64 * 1e-3;
            c.update(t, &measurement(t), &traj.sample(t)).unwrap();
        }
        let next = t + 1e-3;
        let thrust = |mut d: UdeController| {
            let out = d
                .update(next, &measurement(next), &traj.sample(next))
                .unwrap();
            out.command.thrust
        };
        let step = |hand_over: bool| {
            let mut d = c.clone();
            let e = d.load_mass.as_mut().unwrap();
            let m0 = e.m_l;
            e.m_l += dm;
            if hand_over {
                hand_over_mass(
                    d.filters.as_mut().unwrap(),
                    &d.gains,
                    &d.params.model,
                    m0,
                    m0 + dm,
                );
            }
            d
        };
        [thrust(c.clone()), thrust(step(false)), thrust(step(true))]
    }

    #[test]
    fn a_step_of_the_mass_estimate_handed_over_steps_the_thrust_a_tenth_as_much() {
        for dm in [1e-3, 5e-3] {
            // 2 % and 10 % of the default 0.05 kg
            let [t0, without, with] = thrusts_with_a_mass_step(dm);
            let [_, half, _] = thrusts_with_a_mass_step(dm / 2.0);
            let (without, with, half) =
                ((without - t0).abs(), (with - t0).abs(), (half - t0).abs());
            // without the handover the thrust steps in proportion to δ, by δ ‖f‖ (‖f‖ of the
            // order of g)
            assert!(
                without > 0.2 * dm * 9.81,
                "without the handover: {without} N"
            );
            assert!((without / half - 2.0).abs() < 0.05, "first order without");
            // with it, the step through (7) is gone; what is left (7 % at δ = 0.001 kg,
            // measured) is the estimate's other, smaller paths into the law (the
            // attitude-error terms, the jets)
            assert!(
                with < 0.1 * without,
                "with the handover the thrust still steps by {with} N (without: {without} N)"
            );
        }
    }
}
