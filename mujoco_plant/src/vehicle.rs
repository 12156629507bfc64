//! The vehicle as data: the one source of the MuJoCo model (`mjcf.rs`) and of the rigid
//! analytic plant, and the flight controller both plants share (body-rate loop and mixer, as a
//! real flight controller runs them). Paper frame: inertial `e3` down, body frame
//! forward-right-down.

use controller::ModelParams;
use controller::field;
use controller::fields::{Bound, Field, check_fields};
use controller::math::e3;
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use serde::{Deserialize, Serialize};

/// Physical parameters of the quadrotor, load and cable: the paper's `model` and the airframe;
/// and how MuJoCo integrates them.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleParams {
    /// True masses, cable length and gravity. Default: the paper's (Sec. VI).
    pub model: ModelParams,
    pub airframe: Airframe,
    /// MuJoCo's integrator and options (the MuJoCo plant only).
    pub mujoco: MujocoOptions,
}

/// MuJoCo's numerical integrator (`<option integrator>`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Integrator {
    /// 4th-order Runge-Kutta: 4 evaluations of the dynamics a step, about 4 times Euler's cost.
    Rk4,
    /// Semi-implicit Euler (with implicit joint damping; the model has none): one evaluation a
    /// step. Default. Its velocities are staggered half a step, which the plant accounts for
    /// (`plant.rs`); so read, it holds every cross-check bound, closer to the rigid plant than RK4.
    #[default]
    Euler,
    /// Implicit in velocity, with the actuator and passive derivatives: one evaluation a step,
    /// staggered like Euler. With no damping in the model it flies as Euler does.
    Implicitfast,
}

impl controller::Choice for Integrator {
    const WHAT: &'static str = "integrator";
    const ALL: &'static [Self] = &[Integrator::Rk4, Integrator::Euler, Integrator::Implicitfast];
    fn name(self) -> &'static str {
        match self {
            Integrator::Rk4 => "rk4",
            Integrator::Euler => "euler",
            Integrator::Implicitfast => "implicitfast",
        }
    }
    fn help(self) -> &'static str {
        match self {
            Integrator::Rk4 => "4th-order Runge-Kutta: about 4 times Euler's cost",
            Integrator::Euler => "semi-implicit Euler (the default: holds every cross-check bound)",
            Integrator::Implicitfast => "implicit in velocity: as Euler here (no damping)",
        }
    }
}
controller::choice_conversions!(Integrator);

impl Integrator {
    /// The MJCF attribute value.
    pub fn mjcf(&self) -> &'static str {
        match self {
            Integrator::Rk4 => "RK4",
            Integrator::Euler => "Euler",
            Integrator::Implicitfast => "implicitfast",
        }
    }
}

/// How MuJoCo integrates the model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MujocoOptions {
    /// Default `euler`; `rk4` costs about 4 times as much (docs/benchmarks.md).
    pub integrator: Integrator,
    /// Contact detection. The model has no contacts (every geom has contype = conaffinity = 0);
    /// off (the default) skips the collision pass.
    pub contacts: bool,
}

impl Default for MujocoOptions {
    fn default() -> Self {
        MujocoOptions {
            integrator: Integrator::default(),
            contacts: false,
        }
    }
}

/// What the paper's point-mass model leaves out. Where the paper gives no value, the default is
/// an assumption for a 210 g quadrotor and says so.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Airframe {
    /// Principal moments of inertia of the quadrotor `[J_xx, J_yy, J_zz]` [kg m²], body frame.
    /// Assumption (the paper gives none): `[2.4e-4, 2.4e-4, 4.4e-4]`, a 210 g quadrotor with
    /// 8 cm arms.
    pub inertia: [f64; 3],
    /// Distance of each rotor from the centre of mass [m], X configuration. Assumption: 0.08.
    pub arm_length: f64,
    /// Largest thrust of one rotor [N]. Assumption: 1.5 (thrust-to-weight 2.35 with the load).
    pub max_rotor_thrust: f64,
    /// Yaw reaction torque per newton of rotor thrust `c_τ` [m]. Assumption: 0.006.
    pub yaw_torque_coefficient: f64,
    /// First-order motor lag `τ_m` [s] from commanded to actual rotor thrust. Assumption: 0.02.
    pub motor_time_constant: f64,
    /// Tether point in the body frame, relative to the centre of mass [m] (Fig 1c). Default 0.
    pub tether_offset: [f64; 3],
    /// Axial stiffness of the taut cable [N/m]; sets MuJoCo's `solreflimit` (see
    /// [`VehicleParams::cable_time_constant`]). Default 1e4.
    pub cable_stiffness: f64,
}

impl Default for Airframe {
    fn default() -> Self {
        Airframe {
            inertia: [2.4e-4, 2.4e-4, 4.4e-4],
            arm_length: 0.08,
            max_rotor_thrust: 1.5,
            yaw_torque_coefficient: 0.006,
            motor_time_constant: 0.02,
            tether_offset: [0.0; 3],
            cable_stiffness: 1e4,
        }
    }
}

impl Airframe {
    /// Its scalar parameters, with units and admissible ranges (the arrays `inertia` and
    /// `tether_offset` have theirs in [`Airframe::validate`]).
    pub const FIELDS: [Field<Airframe>; 5] = [
        field!(
            Airframe,
            arm_length,
            "m",
            Bound::positive(10.0),
            "Distance of each rotor from the centre of mass"
        ),
        field!(
            Airframe,
            max_rotor_thrust,
            "N",
            Bound::positive(1e4),
            "Largest thrust of one rotor"
        ),
        field!(
            Airframe,
            yaw_torque_coefficient,
            "m",
            Bound::positive(1.0),
            "Yaw reaction torque per newton of rotor thrust"
        ),
        field!(
            Airframe,
            motor_time_constant,
            "s",
            Bound::positive(10.0),
            "First-order motor lag"
        ),
        field!(
            Airframe,
            cable_stiffness,
            "N/m",
            Bound::positive(1e9),
            "Axial stiffness of the taut cable"
        ),
    ];
    /// Each principal moment of inertia [kg m²].
    pub const INERTIA: Bound = Bound::positive(1e3);
    /// Each component of the tether offset [m].
    pub const TETHER_OFFSET: Bound = Bound {
        min: -10.0,
        min_exclusive: false,
        max: 10.0,
    };

    /// An error naming the first parameter outside its admissible range.
    pub fn validate(&self) -> Result<(), String> {
        check_fields("airframe.", &Self::FIELDS, self)?;
        for (i, &v) in self.inertia.iter().enumerate() {
            Self::INERTIA.check(&format!("airframe.inertia[{i}]"), "kg m2", v)?;
        }
        for (i, &v) in self.tether_offset.iter().enumerate() {
            Self::TETHER_OFFSET.check(&format!("airframe.tether_offset[{i}]"), "m", v)?;
        }
        Ok(())
    }
}

impl RateLoopParams {
    /// Each body-rate gain [1/s].
    pub const GAIN: Bound = Bound::positive(1e4);

    pub fn validate(&self) -> Result<(), String> {
        for (i, &v) in self.gains.iter().enumerate() {
            Self::GAIN.check(&format!("rate_loop.gains[{i}]"), "1/s", v)?;
        }
        Ok(())
    }
}

/// Rotor `i`: position in the body frame and the sign of its yaw reaction about body `+z` (down).
pub const ROTOR_LAYOUT: [(f64, f64, f64); 4] = [
    // (x forward, y right) as multiples of arm/√2, yaw sign
    (1.0, 1.0, 1.0),   // front right
    (-1.0, -1.0, 1.0), // back left
    (1.0, -1.0, -1.0), // front left
    (-1.0, 1.0, -1.0), // back right
];

/// The shortest and longest plant step accepted [s].
pub const MIN_TIMESTEP_S: f64 = 1e-6;
pub const MAX_TIMESTEP_S: f64 = 1.0;

impl VehicleParams {
    /// An error unless the physics step `timestep` [s] is within `[1e-6, 1]` s (every plant
    /// calls this: a step of 1e-300 s would never reach the end of a run).
    pub fn check_timestep(timestep: f64) -> Result<(), String> {
        if !(timestep.is_finite() && timestep > 0.0) {
            return Err(format!("plant timestep must be positive, got {timestep}"));
        }
        // a step of 1e-300 s would take forever to reach any time of interest
        if !(MIN_TIMESTEP_S..=MAX_TIMESTEP_S).contains(&timestep) {
            return Err(format!(
                "plant timestep {timestep:e} s is outside [{MIN_TIMESTEP_S:e}, {MAX_TIMESTEP_S:e}] s"
            ));
        }
        Ok(())
    }

    /// An error naming the first parameter outside its admissible range.
    pub fn validate(&self) -> Result<(), String> {
        self.model.validate()?;
        self.airframe.validate()
    }

    /// `J` [kg m²], body frame.
    pub fn inertia_matrix(&self) -> Matrix3<f64> {
        Matrix3::from_diagonal(&Vector3::from(self.airframe.inertia))
    }

    /// Rotor `i`'s position in the body frame [m].
    pub fn rotor_position(&self, i: usize) -> Vector3<f64> {
        let (x, y, _) = ROTOR_LAYOUT[i];
        Vector3::new(x, y, 0.0) * (self.airframe.arm_length / 2f64.sqrt())
    }

    /// Allocation `[T, τ_x, τ_y, τ_z] = A f`: thrust `f_i` along body `-e3` at `r_i` gives the
    /// torque `r_i × (-f_i e3)`, plus the yaw reaction `s_i c_τ f_i e3` (body frame).
    pub fn allocation(&self) -> Matrix4<f64> {
        let mut a = Matrix4::zeros();
        for i in 0..4 {
            let r = self.rotor_position(i);
            let torque = r.cross(&(-e3()))
                + e3() * (ROTOR_LAYOUT[i].2 * self.airframe.yaw_torque_coefficient);
            a[(0, i)] = 1.0;
            a[(1, i)] = torque.x;
            a[(2, i)] = torque.y;
            a[(3, i)] = torque.z;
        }
        a
    }

    /// Rotor thrusts at static hover with the load hanging [N].
    pub fn hover_rotor_thrust(&self) -> f64 {
        (self.model.m_q + self.model.m_l) * self.model.g / 4.0
    }

    /// The cable's constraint time constant for MuJoCo's `solreflimit` [s]: a taut cable of
    /// stiffness `k` between the two masses oscillates at `ω = √(k/μ)`, `μ = m_Q m_L/(m_Q+m_L)`,
    /// so `timeconst = 1/ω`, but not below `2·timestep` [s] (MuJoCo's own floor for stability).
    pub fn cable_time_constant(&self, timestep: f64) -> f64 {
        let ModelParams { m_q, m_l, .. } = self.model;
        let mu = m_q * m_l / (m_q + m_l);
        (mu / self.airframe.cable_stiffness)
            .sqrt()
            .max(2.0 * timestep)
    }
}

/// Body-rate loop gains.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RateLoopParams {
    /// Proportional gains on the body-rate error `[x, y, z]` [1/s]. Default `[40, 40, 20]`.
    pub gains: [f64; 3],
}

impl Default for RateLoopParams {
    fn default() -> Self {
        RateLoopParams {
            gains: [40.0, 40.0, 20.0],
        }
    }
}

/// The flight controller both plants run at the physics rate: body-rate loop
/// `τ = J K (ω_cmd - Ω) + Ω × J Ω`, then the mixer `f = A⁻¹ [T, τ]` clamped to
/// `[0, f_max]` per rotor.
#[derive(Clone, Debug)]
pub struct FlightController {
    j: Matrix3<f64>,
    k: Matrix3<f64>,
    inverse_allocation: Matrix4<f64>,
    max: f64,
}

/// What the flight controller commands the rotors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotorCommand {
    /// Per-rotor thrust commands [N], after clamping.
    pub thrusts: Vector4<f64>,
    /// Whether any rotor hit its limit.
    pub saturated: bool,
}

impl FlightController {
    pub fn new(v: &VehicleParams, r: &RateLoopParams) -> Self {
        FlightController {
            j: v.inertia_matrix(),
            k: Matrix3::from_diagonal(&Vector3::from(r.gains)),
            inverse_allocation: v
                .allocation()
                .try_inverse()
                .expect("the X layout's allocation is invertible"),
            max: v.airframe.max_rotor_thrust,
        }
    }

    /// Rotor commands for the collective thrust `T` [N], commanded body rates [rad/s] and the
    /// measured body rates `Ω` [rad/s] (body frame).
    pub fn rotor_command(
        &self,
        thrust: f64,
        rates_cmd: &Vector3<f64>,
        rates: &Vector3<f64>,
    ) -> RotorCommand {
        let torque = self.j * (self.k * (rates_cmd - rates)) + rates.cross(&(self.j * rates));
        let wanted = self.inverse_allocation * Vector4::new(thrust, torque.x, torque.y, torque.z);
        let thrusts = wanted.map(|f| f.clamp(0.0, self.max));
        RotorCommand {
            thrusts,
            saturated: thrusts != wanted,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn mixer_reproduces_thrust_and_torque_inside_the_limits() {
        let v = VehicleParams::default();
        let fc = FlightController::new(&v, &RateLoopParams::default());
        let cmd = fc.rotor_command(2.5, &Vector3::new(0.3, -0.2, 0.1), &Vector3::zeros());
        assert!(!cmd.saturated);
        let back = v.allocation() * cmd.thrusts;
        let torque = v.inertia_matrix()
            * (Matrix3::from_diagonal(&Vector3::new(40.0, 40.0, 20.0))
                * Vector3::new(0.3, -0.2, 0.1));
        assert_relative_eq!(
            back,
            Vector4::new(2.5, torque.x, torque.y, torque.z),
            epsilon = 1e-12
        );
    }

    #[test]
    fn positive_roll_rate_command_raises_the_left_rotors() {
        // body y is right; a positive roll (about x forward) lifts the left side: rotors with y < 0
        let v = VehicleParams::default();
        let fc = FlightController::new(&v, &RateLoopParams::default());
        let f = fc
            .rotor_command(2.5, &Vector3::new(1.0, 0.0, 0.0), &Vector3::zeros())
            .thrusts;
        for i in 0..4 {
            let y = v.rotor_position(i).y;
            assert_eq!(f[i] > 2.5 / 4.0, y < 0.0, "rotor {i}");
        }
    }

    #[test]
    fn saturation_is_reported() {
        let v = VehicleParams::default();
        let fc = FlightController::new(&v, &RateLoopParams::default());
        assert!(
            fc.rotor_command(10.0, &Vector3::zeros(), &Vector3::zeros())
                .saturated
        );
        assert!(
            fc.rotor_command(-1.0, &Vector3::zeros(), &Vector3::zeros())
                .saturated
        );
    }
}
