//! The state of a rigid quadrotor with a slung load, in the paper's frame, shared by the
//! MuJoCo plant and the rigid analytic plant.

use controller::math::project_out;
use controller::{Command, Measurement};
use nalgebra::{Matrix3, Vector3, Vector4};

/// Full state of the rigid model. Inertial frame `e3` down; body frame forward-right-down.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidState {
    /// Quadrotor centre of mass `p_Q` [m] and velocity `v_Q` [m/s].
    pub p_q: Vector3<f64>,
    pub v_q: Vector3<f64>,
    /// Attitude `R`, body to inertial.
    pub attitude: Matrix3<f64>,
    /// Body angular velocity `Ω` [rad/s], body frame.
    pub body_rates: Vector3<f64>,
    /// Load position `p_L` [m] and velocity `v_L` [m/s].
    pub p_l: Vector3<f64>,
    pub v_l: Vector3<f64>,
    /// Actual rotor thrusts (after the motor lag) [N].
    pub rotor_thrusts: Vector4<f64>,
}

impl RigidState {
    /// What motion capture measures.
    pub fn measurement(&self) -> Measurement {
        Measurement {
            load_position: self.p_l,
            load_velocity: self.v_l,
            quad_position: self.p_q,
            quad_velocity: self.v_q,
            attitude: self.attitude,
        }
    }

    /// The tether point in the inertial frame, for a body-frame offset `o` [m].
    pub fn tether(&self, offset: &Vector3<f64>) -> Vector3<f64> {
        self.p_q + self.attitude * offset
    }

    /// The state with the load hanging from the tether point at `p_l + ℓ n`: cable direction `n`
    /// (normalised), cable rate `ω` [rad/s] (its part along `n` removed), attitude `R`, all
    /// rotors at `rotor_thrust` [N], no body rotation.
    pub fn hanging(
        p_l: Vector3<f64>,
        v_l: Vector3<f64>,
        n: Vector3<f64>,
        omega: Vector3<f64>,
        attitude: Matrix3<f64>,
        ell: f64,
        offset: &Vector3<f64>,
        rotor_thrust: f64,
    ) -> Self {
        let n = n.normalize();
        let omega = project_out(&n, &omega);
        let tether = p_l + n * ell;
        RigidState {
            p_q: tether - attitude * offset,
            v_q: v_l + omega.cross(&n) * ell,
            attitude,
            body_rates: Vector3::zeros(),
            p_l,
            v_l,
            rotor_thrusts: Vector4::repeat(rotor_thrust),
        }
    }
}

/// What a plant step reports besides the state.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct StepReport {
    /// Cable tension [N] (0 when slack).
    pub tension: f64,
    /// The cable is slack (shorter than `ℓ`).
    pub slack: bool,
    /// A rotor command hit its limit.
    pub saturated: bool,
}

/// External forces on the two bodies, inertial frame (`e3` down) [N], held over a step.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ExternalForces {
    /// `d_L`: on the load.
    pub load: Vector3<f64>,
    /// `d_Q`: on the quadrotor (at its centre of mass).
    pub quad: Vector3<f64>,
}

/// The one step interface of both rigid plants (MuJoCo's and the Rust cross-check): each
/// physics step runs the flight controller on the held command, then integrates over the
/// plant's own fixed timestep (given at construction). How many steps make a control period is the runner's
/// choice, not the plant's.
pub trait RigidPhysics {
    /// One physics step with `command` and `forces` held; what happened in it.
    fn physics_step(&mut self, command: &Command, forces: &ExternalForces) -> StepReport;
    /// The state now, paper frame.
    fn rigid_state(&self) -> RigidState;
}
