//! Flights as a lab sees them: the imperfections of sensing and actuation that a real
//! motion-capture lab adds to the ideal loop (docs/realism.md has every value, its range and its
//! source). A scenario's `realism` section (`"ideal"`, `"lab"` or the fields), `--realism lab`
//! on the command line.
//!
//! Every effect acts between the plant and the law, so the analytic, rigid and MuJoCo plants
//! carry it alike (the rotor lag is the rigid plants' own `motor_time_constant`):
//! - **motion-capture latency**: the law at `t` sees the sensor's output of `t - L`
//!   (interpolated between control samples; attitude along the geodesic);
//! - **motion-capture noise**: the sensor's position noise;
//! - **thrust map and battery**: the thrust delivered is `k (1 - σ t/60) T` for a commanded `T`;
//! - **rotor lag**: the rotors' first-order time constant (the law is still told the
//!   airframe's);
//! - **drag**: the quadratic drag of `disturbance.drag_*` against still air (not only in wind),
//!   and the rotors' induced drag `-c_r Π(r)(v_Q - w)`, linear in the air-relative velocity in
//!   the rotor plane;
//! - **gyro bias and noise**: the rate loop `τ = J K(ω_cmd - Ω_meas)` with
//!   `Ω_meas = Ω + b + ν`, which is the rate loop fed `ω_cmd - b - ν`;
//! - **command-link delay**: a command reaches the vehicle `d` after it was computed.
//!
//! With every effect off (`ideal`, the default) nothing here runs: results are bit-identical to
//! a build without it.

use controller::field;
use controller::fields::{Bound, Field, check_fields};
use controller::math::exp_so3;
use controller::{Command, Measurement};
use nalgebra::{Matrix3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// The imperfections of one flight. [`Realism::default`] is the ideal loop (every effect off),
/// [`Realism::lab`] the documented lab profile.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Realism {
    /// Motion-capture latency `L` [s]: the law at `t` sees the sensor's output of `t - L`.
    /// Ideal 0.
    pub mocap_latency_s: f64,
    /// Motion-capture position noise per axis [m], in place of `sensing.position_noise_m`
    /// (`null`: the scenario's).
    pub mocap_position_noise_m: Option<f64>,
    /// Motion-capture frame rate [Hz], where it is slower than the control rate: between frames
    /// the law sees the last frame again (`null`: a frame at every control sample).
    pub mocap_rate_hz: Option<f64>,
    /// Thrust delivered per thrust commanded, `k` (a thrust-map error). Ideal 1.
    pub thrust_scale: f64,
    /// Thrust lost per minute of flight at a fixed command, `σ` (battery sag) [1/min]. Ideal 0.
    pub battery_sag_per_min: f64,
    /// The rotors' first-order time constant [s], in place of the airframe's (the law is still
    /// declared the airframe's). `null`: the airframe's.
    pub motor_time_constant_s: Option<f64>,
    /// Still-air drag: the quadratic drag of `disturbance.drag_*` at all times, and the rotors'
    /// induced drag. Ideal off.
    pub drag: bool,
    /// The rotors' induced drag `c_r` [N s/m] (with `drag`).
    pub rotor_drag_n_s_m: f64,
    /// Gyro bias `b` of the onboard rate loop, body axes [rad/s]. Ideal 0.
    pub gyro_bias_rad_s: [f64; 3],
    /// Gyro noise `ν`, standard deviation per axis at each plant step [rad/s]. Ideal 0.
    pub gyro_noise_rad_s: f64,
    /// Command-link delay `d` [s]. Ideal 0.
    pub command_delay_s: f64,
    /// Seed of the gyro noise.
    pub seed: u64,
}

impl Default for Realism {
    fn default() -> Self {
        Realism {
            mocap_latency_s: 0.0,
            mocap_position_noise_m: None,
            mocap_rate_hz: None,
            thrust_scale: 1.0,
            battery_sag_per_min: 0.0,
            motor_time_constant_s: None,
            drag: false,
            rotor_drag_n_s_m: 0.0,
            gyro_bias_rad_s: [0.0; 3],
            gyro_noise_rad_s: 0.0,
            command_delay_s: 0.0,
            seed: 5,
        }
    }
}

/// How a scenario writes its realism: a profile's name or the fields.
#[derive(Deserialize)]
#[serde(untagged)]
enum RealismSpec {
    Named(String),
    Fields(Realism),
}

/// A scenario's `realism`: `"ideal"`, `"lab"` or the fields (`#[serde(deserialize_with)]`).
pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Realism, D::Error> {
    match RealismSpec::deserialize(d)? {
        RealismSpec::Named(name) => Realism::profile(&name).map_err(serde::de::Error::custom),
        RealismSpec::Fields(r) => Ok(r),
    }
}

/// A named profile (`--realism`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Profile {
    Ideal,
    Lab,
}

impl Profile {
    pub fn name(self) -> &'static str {
        match self {
            Profile::Ideal => "ideal",
            Profile::Lab => "lab",
        }
    }
}

/// One imperfection of [`Realism`], for the study that switches them on one at a time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Effect {
    MocapLatency,
    MocapNoise,
    ThrustMap,
    BatterySag,
    RotorLag,
    Drag,
    Gyro,
    CommandDelay,
}

impl Effect {
    pub const ALL: [Effect; 8] = [
        Effect::MocapLatency,
        Effect::MocapNoise,
        Effect::ThrustMap,
        Effect::BatterySag,
        Effect::RotorLag,
        Effect::Drag,
        Effect::Gyro,
        Effect::CommandDelay,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Effect::MocapLatency => "mocap latency",
            Effect::MocapNoise => "mocap noise",
            Effect::ThrustMap => "thrust map",
            Effect::BatterySag => "battery sag",
            Effect::RotorLag => "rotor lag",
            Effect::Drag => "drag",
            Effect::Gyro => "gyro bias+noise",
            Effect::CommandDelay => "command delay",
        }
    }

    /// Copy this effect's part of `from` into `to`.
    fn copy(self, from: &Realism, to: &mut Realism) {
        match self {
            Effect::MocapLatency => {
                to.mocap_latency_s = from.mocap_latency_s;
                to.mocap_rate_hz = from.mocap_rate_hz;
            }
            Effect::MocapNoise => to.mocap_position_noise_m = from.mocap_position_noise_m,
            Effect::ThrustMap => to.thrust_scale = from.thrust_scale,
            Effect::BatterySag => to.battery_sag_per_min = from.battery_sag_per_min,
            Effect::RotorLag => to.motor_time_constant_s = from.motor_time_constant_s,
            Effect::Drag => {
                to.drag = from.drag;
                to.rotor_drag_n_s_m = from.rotor_drag_n_s_m;
            }
            Effect::Gyro => {
                to.gyro_bias_rad_s = from.gyro_bias_rad_s;
                to.gyro_noise_rad_s = from.gyro_noise_rad_s;
            }
            Effect::CommandDelay => to.command_delay_s = from.command_delay_s,
        }
    }
}

/// A range `[lo, hi]` a lab parameter is drawn from in the Monte-Carlo (docs/realism.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    pub lo: f64,
    pub hi: f64,
}

const fn range(lo: f64, hi: f64) -> Range {
    Range { lo, hi }
}

/// The lab profile's ranges (docs/realism.md gives each one's source).
pub struct LabRanges {
    pub mocap_latency_s: Range,
    pub mocap_position_noise_m: Range,
    pub thrust_scale: Range,
    pub battery_sag_per_min: Range,
    pub motor_time_constant_s: Range,
    pub rotor_drag_n_s_m: Range,
    pub drag_quad_kg_m: Range,
    pub drag_load_kg_m: Range,
    pub gyro_bias_rad_s: Range,
    pub gyro_noise_rad_s: Range,
    pub command_delay_s: Range,
}

/// The ranges of [`Realism::lab`], fixed from the sources (docs/realism.md). The latency and
/// the link split one end-to-end figure: 6-26 ms from the cameras to the vehicle (a first
/// version gave each of them the whole range, counting the link twice).
pub const LAB_RANGES: LabRanges = LabRanges {
    mocap_latency_s: range(0.004, 0.016),
    mocap_position_noise_m: range(3e-4, 2e-3),
    thrust_scale: range(0.95, 1.05),
    battery_sag_per_min: range(0.0, 0.04),
    motor_time_constant_s: range(0.0125, 0.05),
    rotor_drag_n_s_m: range(0.05, 0.095),
    drag_quad_kg_m: range(2.8e-3, 1.2e-2),
    drag_load_kg_m: range(1.9e-4, 7.6e-4),
    gyro_bias_rad_s: range(-0.0175, 0.0175),
    gyro_noise_rad_s: range(0.003, 0.008),
    command_delay_s: range(0.002, 0.010),
};

impl Realism {
    /// The profile a scenario or `--realism` names: `ideal` or `lab`.
    pub fn profile(name: &str) -> Result<Realism, String> {
        match name {
            "ideal" => Ok(Realism::default()),
            "lab" => Ok(Realism::lab()),
            other => Err(format!(
                "unknown realism profile '{other}': ideal or lab (or the fields, docs/realism.md)"
            )),
        }
    }

    /// The lab profile: one value of each imperfection (docs/realism.md).
    pub fn lab() -> Realism {
        Realism {
            mocap_latency_s: 0.010,
            mocap_position_noise_m: Some(5e-4),
            mocap_rate_hz: Some(100.0),
            thrust_scale: 0.95,
            battery_sag_per_min: 0.02,
            motor_time_constant_s: Some(0.025),
            drag: true,
            rotor_drag_n_s_m: 0.07,
            gyro_bias_rad_s: [0.0087, -0.0087, 0.0087],
            gyro_noise_rad_s: 0.0055,
            command_delay_s: 0.005,
            seed: 5,
        }
    }

    /// The ideal loop with only `effect` as in `profile`.
    pub fn only(effect: Effect, profile: &Realism) -> Realism {
        let mut r = Realism {
            seed: profile.seed,
            ..Realism::default()
        };
        effect.copy(profile, &mut r);
        r
    }

    /// Every effect off.
    pub fn is_ideal(&self) -> bool {
        let d = Realism::default();
        Realism {
            seed: d.seed,
            ..self.clone()
        } == d
    }

    /// A Monte-Carlo draw: every parameter uniform in [`LAB_RANGES`], the drag on, and the
    /// quadratic drag coefficients `(quad, load)` [kg/m] to set in the scenario's disturbance.
    pub fn draw(rng: &mut ChaCha8Rng) -> (Realism, f64, f64) {
        let r = &LAB_RANGES;
        let seed: u64 = rng.random();
        let mut u = |x: Range| rng.random_range(x.lo..=x.hi);
        let realism = Realism {
            mocap_latency_s: u(r.mocap_latency_s),
            mocap_position_noise_m: Some(u(r.mocap_position_noise_m)),
            mocap_rate_hz: Some(100.0),
            thrust_scale: u(r.thrust_scale),
            battery_sag_per_min: u(r.battery_sag_per_min),
            motor_time_constant_s: Some(u(r.motor_time_constant_s)),
            drag: true,
            rotor_drag_n_s_m: u(r.rotor_drag_n_s_m),
            gyro_bias_rad_s: [
                u(r.gyro_bias_rad_s),
                u(r.gyro_bias_rad_s),
                u(r.gyro_bias_rad_s),
            ],
            gyro_noise_rad_s: u(r.gyro_noise_rad_s),
            command_delay_s: u(r.command_delay_s),
            seed,
        };
        let quad = u(r.drag_quad_kg_m);
        let load = u(r.drag_load_kg_m);
        (realism, quad, load)
    }

    /// Its real parameters, with units and admissible ranges.
    pub const FIELDS: [Field<Realism>; 6] = [
        field!(
            Realism,
            mocap_latency_s,
            "s",
            Bound::non_negative(1.0),
            "Motion-capture latency"
        ),
        field!(
            Realism,
            thrust_scale,
            "",
            Bound {
                min: 0.1,
                min_exclusive: false,
                max: 10.0
            },
            "Thrust delivered per thrust commanded"
        ),
        field!(
            Realism,
            battery_sag_per_min,
            "1/min",
            Bound::non_negative(0.5),
            "Thrust lost per minute of flight"
        ),
        field!(
            Realism,
            rotor_drag_n_s_m,
            "N s/m",
            Bound::non_negative(100.0),
            "Rotor induced drag"
        ),
        field!(
            Realism,
            gyro_noise_rad_s,
            "rad/s",
            Bound::non_negative(10.0),
            "Gyro noise per plant step"
        ),
        field!(
            Realism,
            command_delay_s,
            "s",
            Bound::non_negative(1.0),
            "Command-link delay"
        ),
    ];

    pub fn validate(&self) -> Result<(), String> {
        check_fields("realism.", &Self::FIELDS, self)?;
        if let Some(v) = self.mocap_rate_hz {
            Bound::positive(1e6).check("realism.mocap_rate_hz", "Hz", v)?;
        }
        if let Some(v) = self.mocap_position_noise_m {
            Bound::non_negative(1.0).check("realism.mocap_position_noise_m", "m", v)?;
        }
        if let Some(v) = self.motor_time_constant_s {
            Bound::non_negative(1.0).check("realism.motor_time_constant_s", "s", v)?;
        }
        for (i, b) in self.gyro_bias_rad_s.iter().enumerate() {
            Bound::symmetric(10.0).check(&format!("realism.gyro_bias_rad_s[{i}]"), "rad/s", *b)?;
        }
        Ok(())
    }
}

/// The realism of one flight as it runs: the latency's and the link's buffers, the gyro's noise.
#[derive(Clone, Debug)]
pub struct RealismState {
    pub cfg: Realism,
    rng: ChaCha8Rng,
    /// The sensor's outputs at the last control samples, oldest first.
    seen: VecDeque<(f64, Measurement)>,
    /// The commands computed at the last control samples, oldest first.
    sent: VecDeque<(f64, Command)>,
    /// The last motion-capture frame and its index (`mocap_rate_hz`).
    frame: Option<(i64, Measurement)>,
}

impl RealismState {
    pub fn new(cfg: &Realism) -> Self {
        RealismState {
            cfg: cfg.clone(),
            rng: ChaCha8Rng::seed_from_u64(cfg.seed),
            seen: VecDeque::new(),
            sent: VecDeque::new(),
            frame: None,
        }
    }

    /// What the law sees at `t` of the sensor's output `now`: that output `L` ago, linearly
    /// interpolated between control samples (positions, velocities; the attitude along the
    /// geodesic); before the first sample is `L` old, the first sample.
    pub fn delayed(&mut self, t: f64, now: Measurement) -> Measurement {
        // a slower frame rate than the control's: the last frame until the next one
        let now = match self.cfg.mocap_rate_hz {
            Some(rate) => {
                let index = (t * rate + 1e-9).floor() as i64;
                match self.frame {
                    Some((i, held)) if i == index => held,
                    _ => {
                        self.frame = Some((index, now));
                        now
                    }
                }
            }
            None => now,
        };
        let latency = self.cfg.mocap_latency_s;
        if latency <= 0.0 {
            return now;
        }
        self.seen.push_back((t, now));
        let want = t - latency;
        // keep one sample at or before `want`
        while self.seen.len() > 2 && self.seen[1].0 <= want {
            self.seen.pop_front();
        }
        let (t0, a) = self.seen[0];
        if want <= t0 {
            return a;
        }
        let (t1, b) = self.seen[1];
        let f = ((want - t0) / (t1 - t0)).clamp(0.0, 1.0);
        // a whole number of samples is exactly that sample (not a rounding's interpolation)
        if f > 1.0 - 1e-6 {
            return b;
        }
        if f < 1e-6 {
            return a;
        }
        let lerp = |x: &Vector3<f64>, y: &Vector3<f64>| x + (y - x) * f;
        let rel: Matrix3<f64> = a.attitude.transpose() * b.attitude;
        let axis = controller::math::vee(&(rel - rel.transpose())) / 2.0;
        let angle = ((rel.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos();
        let s = angle.sin();
        let log = if s.abs() > 1e-12 {
            axis * (angle / s)
        } else {
            axis
        };
        Measurement {
            load_position: lerp(&a.load_position, &b.load_position),
            load_velocity: lerp(&a.load_velocity, &b.load_velocity),
            quad_position: lerp(&a.quad_position, &b.quad_position),
            quad_velocity: lerp(&a.quad_velocity, &b.quad_velocity),
            attitude: a.attitude * exp_so3(&(log * f)),
        }
    }

    /// Record the command computed at `t` (for the link's delay).
    pub fn send(&mut self, t: f64, command: Command) {
        if self.cfg.command_delay_s <= 0.0 {
            self.sent.clear();
        }
        self.sent.push_back((t, command));
        let arrived = |s: &VecDeque<(f64, Command)>, i: usize| s[i].0 + self.cfg.command_delay_s;
        while self.sent.len() > 2 && arrived(&self.sent, 1) <= t - 1.0 {
            self.sent.pop_front();
        }
    }

    /// What the vehicle's rate loop and rotors get at plant time `ts` of the command `held`
    /// (the one sent last): the command that has arrived by `ts` over the link, its thrust
    /// through the thrust map and the battery, its body rates less the gyro's bias and noise.
    pub fn actuate(&mut self, ts: f64, held: &Command) -> Command {
        let c = &self.cfg;
        let mut command = *held;
        if c.command_delay_s > 0.0 {
            // the latest command that has arrived (the first until any has)
            let due = ts - c.command_delay_s + 1e-12;
            while self.sent.len() > 1 && self.sent[1].0 <= due {
                self.sent.pop_front();
            }
            command = self.sent.front().map_or(*held, |s| s.1);
        }
        command.thrust *= c.thrust_scale * (1.0 - c.battery_sag_per_min * ts / 60.0).max(0.0);
        let bias = Vector3::from(c.gyro_bias_rad_s);
        command.body_rates -= bias;
        if c.gyro_noise_rad_s > 0.0 {
            let mut g = || -> f64 { StandardNormal.sample(&mut self.rng) };
            let noise = Vector3::new(g(), g(), g()) * c.gyro_noise_rad_s;
            command.body_rates -= noise;
        }
        command
    }

    /// The rotors' induced drag on the quadrotor at the true state `m` in the wind `w` [N]:
    /// `-c_r Π(r)(v_Q - w)`, `r = R e3` the thrust axis.
    pub fn rotor_drag(&self, m: &Measurement, w: &Vector3<f64>) -> Vector3<f64> {
        if !self.cfg.drag || self.cfg.rotor_drag_n_s_m == 0.0 {
            return Vector3::zeros();
        }
        let r = m.attitude * controller::math::e3();
        let rel = m.quad_velocity - w;
        -(rel - r * r.dot(&rel)) * self.cfg.rotor_drag_n_s_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(x: f64) -> Measurement {
        Measurement {
            load_position: Vector3::new(x, 0.0, 0.0),
            load_velocity: Vector3::new(0.0, x, 0.0),
            quad_position: Vector3::new(0.0, 0.0, x),
            quad_velocity: Vector3::new(x, x, 0.0),
            attitude: exp_so3(&Vector3::new(0.0, 0.0, x)),
        }
    }

    #[test]
    fn a_latency_of_k_samples_delays_the_measurement_by_exactly_k_samples() {
        let h = 0.01;
        let mut r = RealismState::new(&Realism {
            mocap_latency_s: 3.0 * h,
            ..Realism::default()
        });
        for i in 0..20 {
            let seen = r.delayed(i as f64 * h, at(i as f64));
            let expect = at((i as f64 - 3.0).max(0.0));
            assert_eq!(seen.load_position, expect.load_position, "sample {i}");
            assert!((seen.attitude - expect.attitude).norm() < 1e-12);
        }
    }

    #[test]
    fn a_slower_motion_capture_holds_its_last_frame() {
        let h = 0.01;
        let mut r = RealismState::new(&Realism {
            mocap_rate_hz: Some(50.0),
            ..Realism::default()
        });
        for i in 0..10 {
            let seen = r.delayed(i as f64 * h, at(i as f64));
            // a frame every 20 ms: samples 0, 2, 4, ... are new, the odd ones repeat them
            assert_eq!(
                seen.load_position,
                at((i - i % 2) as f64).load_position,
                "sample {i}"
            );
        }
    }

    #[test]
    fn a_sub_sample_latency_interpolates_between_samples() {
        let h = 0.01;
        let mut r = RealismState::new(&Realism {
            mocap_latency_s: 1.25 * h,
            ..Realism::default()
        });
        let mut last = at(0.0);
        for i in 0..10 {
            last = r.delayed(i as f64 * h, at(0.1 * i as f64));
        }
        // at sample 9: the output of sample 7.75
        let expect = at(0.775);
        assert!((last.load_position - expect.load_position).norm() < 1e-12);
        assert!((last.attitude - expect.attitude).norm() < 1e-12);
    }

    #[test]
    fn a_thrust_map_error_scales_the_thrust_and_a_gyro_bias_offsets_the_rates() {
        let mut r = RealismState::new(&Realism {
            thrust_scale: 0.9,
            gyro_bias_rad_s: [0.01, -0.02, 0.03],
            ..Realism::default()
        });
        let c = Command {
            thrust: 2.0,
            body_rates: Vector3::new(0.1, 0.2, 0.3),
        };
        let a = r.actuate(5.0, &c);
        assert_eq!(a.thrust, 2.0 * 0.9);
        assert!((a.body_rates - Vector3::new(0.09, 0.22, 0.27)).norm() < 1e-15);
        // the battery: 3 %/min for 2 min is 6 % less
        let mut r = RealismState::new(&Realism {
            battery_sag_per_min: 0.03,
            ..Realism::default()
        });
        assert!((r.actuate(120.0, &c).thrust - 2.0 * 0.94).abs() < 1e-15);
    }

    #[test]
    fn the_link_delivers_each_command_its_delay_late() {
        let mut r = RealismState::new(&Realism {
            command_delay_s: 0.005,
            ..Realism::default()
        });
        let cmd = |x: f64| Command {
            thrust: x,
            body_rates: Vector3::zeros(),
        };
        let h = 0.01;
        for i in 0..5 {
            let t = i as f64 * h;
            r.send(t, cmd(i as f64));
            for k in 0..10 {
                let ts = t + k as f64 * 1e-3;
                let expect = if k < 5 && i > 0 { i - 1 } else { i };
                assert_eq!(
                    r.actuate(ts, &cmd(i as f64)).thrust,
                    expect as f64,
                    "{i} {k}"
                );
            }
        }
    }

    #[test]
    fn the_drag_of_a_still_vehicle_in_still_air_is_zero_and_it_opposes_motion() {
        let r = RealismState::new(&Realism::lab());
        let mut m = at(0.0);
        m.quad_velocity = Vector3::zeros();
        assert_eq!(r.rotor_drag(&m, &Vector3::zeros()), Vector3::zeros());
        m.quad_velocity = Vector3::new(1.0, 0.0, 0.0);
        let d = r.rotor_drag(&m, &Vector3::zeros());
        assert!((d - Vector3::new(-0.07, 0.0, 0.0)).norm() < 1e-15);
        // along the thrust axis the rotors add none
        m.quad_velocity = Vector3::new(0.0, 0.0, 1.0);
        assert_eq!(r.rotor_drag(&m, &Vector3::zeros()), Vector3::zeros());
    }

    #[test]
    fn the_ideal_profile_is_ideal_and_lab_is_not() {
        assert!(Realism::default().is_ideal());
        assert!(Realism::profile("ideal").unwrap().is_ideal());
        assert!(!Realism::lab().is_ideal());
        for e in Effect::ALL {
            assert!(!Realism::only(e, &Realism::lab()).is_ideal(), "{e:?}");
        }
        assert!(
            Realism::profile("lub")
                .unwrap_err()
                .contains("ideal or lab")
        );
    }
}
