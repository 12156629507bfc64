//! What goes into and comes out of a controller. All vectors in the paper's inertial frame
//! (`e3` down) unless a field says "body".

use crate::trajectory::TrajectoryPoint;
use nalgebra::{Matrix3, Vector3};

/// The measured state of the system (motion capture: positions, velocities, attitude).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement {
    /// Load position `p_L` [m].
    pub load_position: Vector3<f64>,
    /// Load velocity `v_L` [m/s].
    pub load_velocity: Vector3<f64>,
    /// Quadrotor position `p_Q` [m] (centre of mass).
    pub quad_position: Vector3<f64>,
    /// Quadrotor velocity `v_Q` [m/s].
    pub quad_velocity: Vector3<f64>,
    /// Attitude `R` ∈ SO(3), body {B} to inertial {I}.
    pub attitude: Matrix3<f64>,
}

impl Measurement {
    /// Cable direction and angular velocity from measured positions and velocities, eq (2),
    /// normalised by the measured distance (so a wrongly believed `ℓ` does not bend `n` off S²):
    /// `n = (p_Q - p_L)/‖p_Q - p_L‖`, `ω = d × ḋ/‖d‖²` with `d = p_Q - p_L`.
    pub fn cable_state(&self) -> Result<(Vector3<f64>, Vector3<f64>), ControlError> {
        let d = self.quad_position - self.load_position;
        let len2 = d.norm_squared();
        if !(len2 > 1e-12) {
            return Err(ControlError::CableDegenerate);
        }
        let n = d / len2.sqrt();
        let omega = d.cross(&(self.quad_velocity - self.load_velocity)) / len2;
        Ok((n, omega))
    }

    /// The name of the first non-finite field, if any.
    pub fn first_non_finite(&self) -> Option<&'static str> {
        // Fast path: `x * 0` is ±0 for every finite `x` and NaN otherwise, and a sum of zeros
        // cannot overflow, so the sum is 0 exactly when every field is finite.
        let vectors = [
            &self.load_position,
            &self.load_velocity,
            &self.quad_position,
            &self.quad_velocity,
        ];
        let probe: f64 = vectors
            .iter()
            .flat_map(|v| v.iter())
            .map(|x| x * 0.0)
            .sum::<f64>()
            + self.attitude.iter().map(|x| x * 0.0).sum::<f64>();
        if probe == 0.0 {
            return None;
        }
        let fields = [
            ("load_position", self.load_position),
            ("load_velocity", self.load_velocity),
            ("quad_position", self.quad_position),
            ("quad_velocity", self.quad_velocity),
        ];
        for (name, v) in fields {
            if !v.iter().all(|x| x.is_finite()) {
                return Some(name);
            }
        }
        if !self.attitude.iter().all(|x| x.is_finite()) {
            return Some("attitude");
        }
        None
    }
}

/// The controller's command, eq (21): what a quadrotor's flight controller takes.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Command {
    /// Collective thrust `T` [N], along `-r = -R e3` (up at hover).
    pub thrust: f64,
    /// Body angular velocity `ω_Q` [rad/s], body frame.
    pub body_rates: Vector3<f64>,
}

/// Internal signals of a law, for logging and plots: a core every law computes, and the terms
/// of the law that ran ([`LawTerms`]), each named after what that law really computes.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Diagnostics {
    /// Load position error `e_p = p_L - p_d` [m].
    pub e_p: Vector3<f64>,
    /// Load velocity error `e_v = v_L - ṗ_d` [m/s].
    pub e_v: Vector3<f64>,
    /// Measured cable direction `n = (p_Q - p_L)/‖p_Q - p_L‖` (load to quadrotor).
    pub n: Vector3<f64>,
    /// Measured cable angular velocity `ω` [rad/s].
    pub omega: Vector3<f64>,
    /// The cable direction the law steers to (load to quadrotor).
    pub n_d: Vector3<f64>,
    /// The law's own terms.
    pub law: LawTerms,
}

/// The terms of the law that ran.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LawTerms {
    Ude(UdeTerms),
    Geometric(GeometricTerms),
}

impl Default for LawTerms {
    fn default() -> Self {
        LawTerms::Ude(UdeTerms::default())
    }
}

impl LawTerms {
    /// The cable tension the law asks for [N]: `T_x = nᵀF_xd` (10) for the UDE law, `-Aᵀq` for
    /// the geometric law.
    pub fn tension_demand(&self) -> f64 {
        match self {
            LawTerms::Ude(u) => u.t_x,
            LawTerms::Geometric(g) => g.tension_demand,
        }
    }
    /// The UDE law's terms, if it was the UDE law.
    pub fn ude(&self) -> Option<&UdeTerms> {
        match self {
            LawTerms::Ude(u) => Some(u),
            LawTerms::Geometric(_) => None,
        }
    }
    /// The load UDE's estimate `Δ̂_L` [m/s²], for the laws that estimate it.
    pub fn delta_l_hat(&self) -> Option<Vector3<f64>> {
        self.ude().map(|u| u.delta_l_hat)
    }
}

/// The UDE law's terms (docs/control-law.md; the paper's eqs (10)-(21)).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct UdeTerms {
    /// Cable rate error `e_ω = S(n)(ω - ω_d)` [rad/s].
    pub e_omega: Vector3<f64>,
    /// Thrust direction error `e_r = r - r_d`.
    pub e_r: Vector3<f64>,
    /// Load UDE estimate `Δ̂_L` [m/s²], eq (14).
    pub delta_l_hat: Vector3<f64>,
    /// Cable UDE estimate `Δ̂_C` [rad/s²].
    pub delta_c_hat: Vector3<f64>,
    /// Virtual load force `F_xd` (13) [N].
    pub f_xd: Vector3<f64>,
    /// Desired cable tension `T_x = nᵀF_xd` (10) [N].
    pub t_x: f64,
    /// Cable torque input `τ_x` [rad/s²].
    pub tau_x: Vector3<f64>,
    /// Equivalent input `F_x` (7) [N].
    pub f_x: Vector3<f64>,
    /// Desired thrust axis `r_d = -F_x/‖F_x‖`.
    pub r_d: Vector3<f64>,
    /// The cable length the law used [m] (docs/control-law.md §9), and whether it is the one
    /// measured from the positions (else the told one).
    pub ell: f64,
    pub ell_measured: bool,
    /// The load mass the law used [kg] (docs/control-law.md §10), and the excitation `|φ̃|²`
    /// [(m/s²)²] its estimate saw (0 where the told mass is used).
    pub m_l: f64,
    pub mass_excitation: f64,
}

/// The geometric law's terms ([SLK13], `controller::geometric`). `q = -n` is its cable
/// direction, quadrotor to load.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct GeometricTerms {
    /// The load loop's force `A` ([SLK13] (27)) [N].
    pub load_force: Vector3<f64>,
    /// Its part along the cable, the tension the law asks: `-Aᵀq` [N].
    pub tension_demand: f64,
    /// Cable direction error `e_q = S(q)² q_c` and its rate error `e_q̇` [1/s].
    pub e_q: Vector3<f64>,
    pub e_q_dot: Vector3<f64>,
    /// The cable loop's thrust vector `F = F_n - F_pd - F_ff` [N].
    pub thrust_vector: Vector3<f64>,
    /// Desired thrust axis `r_c = -F/‖F‖`.
    pub r_c: Vector3<f64>,
    /// Attitude error `e_R = ½ (R_cᵀR - RᵀR_c)^∨`.
    pub e_rot: Vector3<f64>,
}

/// One controller update's result.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ControlOutput {
    pub command: Command,
    pub diagnostics: Diagnostics,
}

/// Why a controller update was refused. The controller's state is unchanged when it is.
#[derive(Clone, Debug, PartialEq)]
pub enum ControlError {
    /// A measurement or reference field is NaN or infinite.
    NonFinite(&'static str),
    /// Update time earlier than the previous one.
    TimeWentBackwards { previous: f64, now: f64 },
    /// Load and quadrotor at the same point: no cable direction.
    CableDegenerate,
    /// `‖F_xd‖` or `‖F_x‖` is zero or the result is not finite: the law is undefined here.
    Singular(&'static str),
}

impl std::fmt::Display for ControlError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ControlError::NonFinite(field) => write!(f, "non-finite input: {field}"),
            ControlError::TimeWentBackwards { previous, now } => {
                write!(
                    f,
                    "update time {now} s is before the previous update at {previous} s"
                )
            }
            ControlError::CableDegenerate => {
                write!(f, "load and quadrotor coincide: cable direction undefined")
            }
            ControlError::Singular(what) => write!(f, "control law singular: {what}"),
        }
    }
}

impl std::error::Error for ControlError {}

/// The checks every controller makes before its law: finite time, measurement and reference.
pub fn check_inputs(
    t: f64,
    m: &Measurement,
    reference: &TrajectoryPoint,
) -> Result<(), ControlError> {
    if let Some(field) = m.first_non_finite() {
        return Err(ControlError::NonFinite(field));
    }
    if !reference.is_finite() {
        return Err(ControlError::NonFinite("reference"));
    }
    if !t.is_finite() {
        return Err(ControlError::NonFinite("time"));
    }
    Ok(())
}

/// One small interface for every controller (UDE and baselines): measured state and reference
/// in, command out.
pub trait Controller: Send {
    /// Compute the command at time `t` [s]. Times must not decrease between calls.
    fn update(
        &mut self,
        t: f64,
        m: &Measurement,
        reference: &TrajectoryPoint,
    ) -> Result<ControlOutput, ControlError>;
    /// Forget all internal state (back to just-constructed).
    fn reset(&mut self);
    /// A short name (`ude`, `geometric`).
    fn name(&self) -> &'static str;
    /// Everything the controller carries between updates, as opaque versioned bytes
    /// (see [`crate::state`]). Parameters are not included: restore into a controller built
    /// from the same [`crate::LawSpec`].
    fn save_state(&self) -> Vec<u8>;
    /// Replace the state with one [`Controller::save_state`] wrote; on error the state is
    /// unchanged and the message says what was wrong (another law, another version, truncated).
    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String>;
    /// A copy behind a new box (state and parameters).
    fn clone_box(&self) -> Box<dyn Controller>;
}

impl Clone for Box<dyn Controller> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

impl std::fmt::Debug for dyn Controller {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Controller({})", self.name())
    }
}
