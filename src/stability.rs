//! `qsls stability`: the sampled closed loop linearised about a hover.
//!
//! The closed loop as the runner flies it is a discrete-time system: at each control sample the
//! controller measures, updates its filters and holds its command over one control period `h`,
//! while the plant (rigid quadrotor, its body-rate loop, the first-order motor lag, the cable,
//! the load) integrates at its own step. Its state at a sample, before the controller's update,
//! is
//! - the **plant** (20 numbers): `p_L` [m], `v_L` [m/s], the cable direction `n` and rate `ω`
//!   [rad/s] as two coordinates each in the plane normal to the equilibrium's `n*` (the taut
//!   cable's constraint leaves no other freedom), the attitude `R = R* exp(S(θ))` as `θ` [rad],
//!   the body rates `Ω` [rad/s], the four rotor thrusts [N] (the quadrotor's position and
//!   velocity follow from the cable);
//! - the **motion-capture loop's memory** (12, when it is on): the previous sample's positions
//!   and filtered velocities (its noise is set to zero here);
//! - the **controller's memory**: the UDE law's filter states ([`UdeFilters`], 36 numbers)
//!   as of the previous update, and the measured cable length `ℓ̂` where the law measures it
//!   (the load-mass estimate holds about a hover: it is linearised as the told mass).
//!
//! [`ClosedLoopMap::step`] is the map `x_k → x_{k+1}` over one control period. Its fixed point (a
//! hover, found by Newton's method from the ideal hover, so a tether offset or wrong parameters
//! are allowed) and its Jacobian by central differences give the local stability of the
//! sampled loop: stable when every eigenvalue of the Jacobian is inside the unit circle. The
//! gain margin of a UDE bandwidth is the factor on it at which the largest eigenvalue magnitude
//! reaches 1.
//!
//! The plant linearised is always the rigid-body one ([`RigidPlant`], the same physics as
//! MuJoCo's, written independently): the analytic plant has no rate loop or motors.
//!
//! [`UdeFilters`]: controller::ude::UdeFilters

use crate::plant::ExternalForces;
use crate::plant::Plant;
use crate::plant::config::PlantKind;
use crate::plant::rigid::RigidPlant;
use crate::scenario::Scenario;
use crate::sensing::Sensor;
use controller::math::{e3, exp_so3, project_out, vee};
use controller::types::Controller;
use controller::ude::UdeFilters;
use controller::{Choice, LawKind, TrajectoryPoint, UdeController, UdeParams};
use mujoco_plant::{RateLoopParams, RigidState, VehicleParams};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3, Vector4};
use serde::Serialize;

/// Numbers of the plant's part of the state.
const PLANT_LEN: usize = 20;
/// Numbers of the motion-capture loop's memory.
const SENSOR_LEN: usize = 12;
/// How long the loop is flown toward its hover where Newton's method does not find it from the
/// ideal one [s].
const FLY_TOWARD_S: f64 = 30.0;
/// Central-difference step on every coordinate (m, m/s, rad, rad/s, N, m/s², rad/s²).
const DIFF_STEP: f64 = 1e-6;

/// The sampled closed loop of a scenario, as a map over one control period.
#[derive(Clone, Debug)]
pub struct ClosedLoopMap {
    vehicle: VehicleParams,
    rate_loop: RateLoopParams,
    plant_dt: f64,
    substeps: usize,
    /// Control period `h` [s].
    pub period: f64,
    pub params: UdeParams,
    sensing: crate::sensing::SensingConfig,
    /// The hover reference: `p_d` [m], every derivative zero.
    reference: TrajectoryPoint,
    /// The equilibrium's attitude `R*` and cable direction `n*`, and a basis `b1, b2` of the
    /// plane normal to `n*` (the coordinates of `n` and `ω`).
    r_star: Matrix3<f64>,
    n_star: Vector3<f64>,
    basis: [Vector3<f64>; 2],
}

impl ClosedLoopMap {
    /// The map of `s`'s closed loop about a hover at its reference's starting point. An error
    /// for a law without UDE filters (`geometric`) or with a numerical differentiator
    /// (`ude-numdiff`: its state is not linearised).
    pub fn new(s: &Scenario) -> Result<Self, String> {
        if !s.realism.is_ideal() {
            return Err(
                "qsls stability linearises the ideal loop; the realism's latency, link, drag and \
                 gyro are not in its map (set realism to \"ideal\", or fly the scenario)"
                    .into(),
            );
        }
        match s.controller.kind {
            LawKind::Geometric | LawKind::UdeNumdiff => {
                return Err(format!(
                    "qsls stability linearises the UDE law with exact derivatives, not '{}'",
                    s.controller.kind.name()
                ));
            }
            _ => {}
        }
        let substeps = (s.control_period_s / s.plant_dt_s).round().max(1.0) as usize;
        let mut sensing = s.sensing.clone();
        sensing.position_noise_m = 0.0;
        sensing.attitude_noise_rad = 0.0;
        let p_d = s.trajectory.build().sample(0.0).p[0];
        let mut params = on_rigid_plant(s).law_spec().ude_params();
        // About a hover the reference's acceleration is constant, so the load-mass estimate's
        // instrument is zero and the estimate holds: the law flies with `m̂_L` as if told it,
        // and its filters feed nothing back. Linearised as told (its held value would only add
        // eigenvalues at exactly 1).
        params.options.load_mass = controller::LoadMassSource::Told;
        let n_star = -e3();
        Ok(ClosedLoopMap {
            vehicle: s.plant.vehicle(),
            rate_loop: s.plant.rate_loop,
            plant_dt: s.plant_dt_s,
            substeps,
            period: s.control_period_s,
            params,
            sensing,
            reference: TrajectoryPoint::at_rest(p_d),
            r_star: exp_so3(&(e3() * params.yaw_d)),
            n_star,
            basis: [Vector3::x(), Vector3::y()],
        })
    }

    /// Numbers in the state.
    pub fn len(&self) -> usize {
        PLANT_LEN + self.sensor_len() + UdeController::new(self.params).filter_vector_len()
    }

    fn sensor_len(&self) -> usize {
        if self.sensing.motion_capture {
            SENSOR_LEN
        } else {
            0
        }
    }

    /// A name for each number of the state.
    pub fn labels(&self) -> Vec<String> {
        let xyz = |name: &str| ["x", "y", "z"].map(|a| format!("{name}.{a}"));
        let mut l: Vec<String> = Vec::with_capacity(self.len());
        l.extend(xyz("plant.p_l"));
        l.extend(xyz("plant.v_l"));
        l.extend(
            [
                "plant.n.b1",
                "plant.n.b2",
                "plant.omega.b1",
                "plant.omega.b2",
            ]
            .map(String::from),
        );
        l.extend(xyz("plant.attitude"));
        l.extend(xyz("plant.body_rates"));
        l.extend((0..4).map(|i| format!("plant.rotor{i}")));
        if self.sensing.motion_capture {
            for name in ["sensor.p_l", "sensor.p_q", "sensor.v_l", "sensor.v_q"] {
                l.extend(xyz(name));
            }
        }
        for name in UdeFilters::NAMES {
            l.extend(xyz(&format!("ude.{name}")));
        }
        if l.len() < self.len() {
            l.push("ude.ell_hat".into());
        }
        l
    }

    /// The plant state for coordinates `x` (the first [`PLANT_LEN`] numbers).
    fn plant_state(&self, x: &[f64]) -> RigidState {
        let v3 = |i: usize| Vector3::new(x[i], x[i + 1], x[i + 2]);
        let [b1, b2] = self.basis;
        let ell = self.vehicle.model.ell;
        let offset = Vector3::from(self.vehicle.airframe.tether_offset);
        let (p_l, v_l) = (v3(0), v3(3));
        let n = (self.n_star + b1 * x[6] + b2 * x[7]).normalize();
        let omega = project_out(&n, &(b1 * x[8] + b2 * x[9]));
        let attitude = self.r_star * exp_so3(&v3(10));
        let body_rates = v3(13);
        let tether = p_l + n * ell;
        let tether_velocity = v_l + omega.cross(&n) * ell;
        RigidState {
            p_q: tether - attitude * offset,
            v_q: tether_velocity - attitude * body_rates.cross(&offset),
            attitude,
            body_rates,
            p_l,
            v_l,
            rotor_thrusts: Vector4::new(x[16], x[17], x[18], x[19]),
        }
    }

    /// The coordinates of a plant state (inverse of [`ClosedLoopMap::plant_state`] on a taut
    /// cable).
    fn plant_coordinates(&self, s: &RigidState) -> Vec<f64> {
        let [b1, b2] = self.basis;
        let offset = Vector3::from(self.vehicle.airframe.tether_offset);
        let d = s.tether(&offset) - s.p_l;
        let n = d / d.norm();
        let tether_velocity = s.v_q + s.attitude * s.body_rates.cross(&offset);
        let n_dot = (tether_velocity - s.v_l) / d.norm();
        let omega = n.cross(&n_dot);
        // n = normalize(n* + a1 b1 + a2 b2): a_i = (b_i·n)/(n*·n)
        let along = self.n_star.dot(&n);
        let theta = log_so3(&(self.r_star.transpose() * s.attitude));
        let mut x = Vec::with_capacity(PLANT_LEN);
        x.extend(s.p_l.iter());
        x.extend(s.v_l.iter());
        x.extend([
            b1.dot(&n) / along,
            b2.dot(&n) / along,
            b1.dot(&omega),
            b2.dot(&omega),
        ]);
        x.extend(theta.iter());
        x.extend(s.body_rates.iter());
        x.extend(s.rotor_thrusts.iter());
        x
    }

    /// `x_{k+1}` for `x_k`: measure, update the controller, hold its command over one control
    /// period. An error where the controller refuses the state (the law is undefined there).
    pub fn step(&self, x: &[f64]) -> Result<Vec<f64>, String> {
        let h = self.period;
        let mut plant = RigidPlant::new(
            self.vehicle,
            self.rate_loop,
            self.plant_dt,
            &self.plant_state(&x[..PLANT_LEN]),
        )?;
        let mut sensor = Sensor::new(&self.sensing);
        let ns = self.sensor_len();
        if ns > 0 {
            let m = &x[PLANT_LEN..PLANT_LEN + ns];
            let v3 = |i: usize| Vector3::new(m[i], m[i + 1], m[i + 2]);
            sensor.set_memory(Some((-h, [v3(0), v3(3), v3(6), v3(9)])));
        }
        let mut ude = UdeController::new(self.params);
        ude.set_filter_vector(-h, &x[PLANT_LEN + ns..])?;
        let seen = sensor.measure(0.0, &plant.measurement());
        let out = ude
            .update(0.0, &seen, &self.reference)
            .map_err(|e| format!("controller: {e}"))?;
        for _ in 0..self.substeps {
            plant.step(&out.command, &ExternalForces::default());
        }
        let mut next = self.plant_coordinates(&plant.state);
        if let Some((_, m)) = sensor.memory().filter(|_| ns > 0) {
            next.extend(m.iter().flat_map(|v| v.iter().copied()));
        }
        next.extend(ude.filter_vector().expect("updated"));
        Ok(next)
    }

    /// The ideal hover: the load at `p_d`, the cable vertical, the rotors at hover thrust, the
    /// controller's memory that of one update there.
    fn ideal_hover(&self) -> Result<Vec<f64>, String> {
        let mut x = vec![0.0; PLANT_LEN];
        x[..3].copy_from_slice(self.reference.p[0].as_slice());
        x[16..20].fill(self.vehicle.hover_rotor_thrust());
        let s = self.plant_state(&x);
        if self.sensing.motion_capture {
            for v in [s.p_l, s.p_q, s.v_l, s.v_q] {
                x.extend(v.iter());
            }
        }
        let mut ude = UdeController::new(self.params);
        ude.update(0.0, &s.measurement(), &self.reference)
            .map_err(|e| format!("controller at the ideal hover: {e}"))?;
        x.extend(ude.filter_vector().expect("updated"));
        Ok(x)
    }

    /// The Jacobian of [`ClosedLoopMap::step`] at `x`, by central differences.
    pub fn jacobian(&self, x: &[f64]) -> Result<DMatrix<f64>, String> {
        jacobian(|x| self.step(x), x, DIFF_STEP)
    }

    /// `Φ(x) - x`, and its largest magnitude (infinite where the law refuses `x`).
    fn residual(&self, x: &[f64]) -> (DVector<f64>, f64) {
        match self.step(x) {
            Ok(fx) => {
                let r = DVector::from_iterator(x.len(), fx.iter().zip(x).map(|(a, b)| a - b));
                let m = r.amax();
                (r, if m.is_finite() { m } else { f64::INFINITY })
            }
            Err(_) => (DVector::zeros(x.len()), f64::INFINITY),
        }
    }

    /// The hover the loop holds: the fixed point of [`ClosedLoopMap::step`] by Newton's method
    /// from the ideal hover, each step halved until the residual falls (a wrong mass puts the
    /// estimates' equilibrium far from the ideal hover's). Returns it and the residual
    /// `‖Φ(x) - x‖∞`.
    pub fn fixed_point(&self) -> Result<(Vec<f64>, f64), String> {
        let start = self.ideal_hover()?;
        self.newton(start.clone()).or_else(|e| {
            // Newton's method did not find it from the ideal hover: fly the loop toward it
            // first (a stable loop converges to its hover), from the closest iterate
            let mut x = start;
            let mut best = (x.clone(), self.residual(&x).1);
            for _ in 0..(FLY_TOWARD_S / self.period).round() as usize {
                x = self.step(&x).map_err(|_| e.clone())?;
                let res = self.residual(&x).1;
                if res < best.1 {
                    best = (x.clone(), res);
                } else if !(res < 10.0) {
                    break; // flown away: an unstable loop
                }
            }
            self.newton(best.0)
        })
    }

    /// Newton's method from `x`, see [`ClosedLoopMap::fixed_point`].
    fn newton(&self, mut x: Vec<f64>) -> Result<(Vec<f64>, f64), String> {
        let (mut r, mut residual) = self.residual(&x);
        if !residual.is_finite() {
            return Err("the law is undefined at the ideal hover".into());
        }
        for _ in 0..40 {
            if residual < 1e-12 {
                break;
            }
            let j = self.jacobian(&x)? - DMatrix::identity(x.len(), x.len());
            let dx = j
                .lu()
                .solve(&r)
                .ok_or("the linearised loop has an eigenvalue at 1: no isolated hover")?;
            let mut step = 1.0;
            loop {
                let trial: Vec<f64> = x.iter().zip(dx.iter()).map(|(a, d)| a - d * step).collect();
                let (r_trial, res_trial) = self.residual(&trial);
                if res_trial < residual || step < 1e-3 {
                    (x, r, residual) = (trial, r_trial, res_trial);
                    break;
                }
                step /= 2.0;
            }
            if !residual.is_finite() {
                return Err("no hover found: Newton's method left the law's domain".into());
            }
        }
        Ok((x, residual))
    }
}

/// `θ` with `exp(S(θ)) = R`, for a rotation `R` of angle below π; exact down to the smallest
/// angles (nalgebra's `scaled_axis` returns zero below its epsilon, which would hide the
/// attitude from a central difference of step 1e-6).
fn log_so3(r: &Matrix3<f64>) -> Vector3<f64> {
    let angle = ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos();
    // vee((R - Rᵀ)/2) = sin(angle) axis
    let factor = if angle < 1e-4 {
        1.0 + angle * angle / 6.0
    } else {
        angle / angle.sin()
    };
    vee(&((r - r.transpose()) * 0.5)) * factor
}

/// The Jacobian of `f` at `x` by central differences of step `eps`.
pub fn jacobian(
    f: impl Fn(&[f64]) -> Result<Vec<f64>, String>,
    x: &[f64],
    eps: f64,
) -> Result<DMatrix<f64>, String> {
    let n = x.len();
    let mut j = DMatrix::zeros(n, n);
    let mut xp = x.to_vec();
    for i in 0..n {
        xp[i] = x[i] + eps;
        let plus = f(&xp)?;
        xp[i] = x[i] - eps;
        let minus = f(&xp)?;
        xp[i] = x[i];
        for (r, (a, b)) in plus.iter().zip(&minus).enumerate() {
            j[(r, i)] = (a - b) / (2.0 * eps);
        }
    }
    Ok(j)
}

/// An eigenvalue `re + i im` of a map over one period.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Eigenvalue {
    pub re: f64,
    pub im: f64,
}

impl Eigenvalue {
    pub fn magnitude(&self) -> f64 {
        self.re.hypot(self.im)
    }
    /// Its frequency for a period of `h` [s]: `|arg λ|/(2π h)` [Hz].
    pub fn frequency_hz(&self, h: f64) -> f64 {
        self.im.atan2(self.re).abs() / (2.0 * std::f64::consts::PI * h)
    }
}

/// The eigenvalue of largest magnitude (the upper one of a conjugate pair).
///
/// The matrix is balanced first (Parlett-Reinsch: the state mixes metres, newtons and rad/s²),
/// and the Schur iteration is bounded: nalgebra's unbounded one does not return on some of these
/// matrices. An error if it does not converge.
pub fn dominant_eigenvalue(j: &DMatrix<f64>) -> Result<Eigenvalue, String> {
    let mut m = j.clone();
    nalgebra::linalg::balancing::balance_parlett_reinsch(&mut m);
    let schur = nalgebra::linalg::Schur::try_new(m, 1e-13, 100_000)
        .ok_or("the eigenvalues of the linearised loop did not converge (Schur iteration)")?;
    Ok(schur
        .complex_eigenvalues()
        .iter()
        .map(|c| Eigenvalue {
            re: c.re,
            im: c.im.abs(),
        })
        .fold(Eigenvalue { re: 0.0, im: 0.0 }, |best, e| {
            if e.magnitude() > best.magnitude() {
                e
            } else {
                best
            }
        }))
}

/// The magnitude of each component of an eigenvector of `j` for its eigenvalue `l` (unit
/// largest component), by inverse iteration on the real form of `(J - λI) v = 0`.
pub fn eigenvector_magnitudes(j: &DMatrix<f64>, l: Eigenvalue) -> Vec<f64> {
    let n = j.nrows();
    // [[J - aI, bI], [-bI, J - aI]] [x; y] = 0 for v = x + iy, λ = a + ib (a shifted a hair)
    let a = l.re + 1e-9 * (1.0 + l.magnitude());
    let mut m = DMatrix::zeros(2 * n, 2 * n);
    let shifted = j - DMatrix::identity(n, n) * a;
    m.view_mut((0, 0), (n, n)).copy_from(&shifted);
    m.view_mut((n, n), (n, n)).copy_from(&shifted);
    for i in 0..n {
        m[(i, n + i)] = l.im;
        m[(n + i, i)] = -l.im;
    }
    let lu = m.lu();
    let mut z = DVector::from_element(2 * n, 1.0);
    for _ in 0..4 {
        match lu.solve(&z) {
            Some(next) if next.amax().is_finite() && next.amax() > 0.0 => {
                z = &next / next.amax();
            }
            _ => break,
        }
    }
    let mags: Vec<f64> = (0..n).map(|i| z[i].hypot(z[n + i])).collect();
    let top = mags.iter().cloned().fold(0.0, f64::max);
    mags.iter()
        .map(|m| if top > 0.0 { m / top } else { 0.0 })
        .collect()
}

/// One UDE bandwidth's margin.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GainMargin {
    /// `k_l`, `k_c`, `k_x`, `k_y`.
    pub gain: String,
    /// Its value as configured, and as the law uses it (after the gain schedule) [1/s].
    pub value: f64,
    pub in_use: f64,
    /// The factor on it at which the largest eigenvalue magnitude reaches 1: above 1 when the
    /// loop is stable (it stays stable up to that factor), below 1 when it is not (it becomes
    /// stable below that factor); `None` when no factor in `[1/MARGIN_SEARCH, MARGIN_SEARCH]`
    /// reaches 1, or the gain is 0 (unused).
    pub factor: Option<f64>,
}

/// The widest factor the gain margins are searched over.
pub const MARGIN_SEARCH: f64 = 50.0;

/// What `qsls stability` reports.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StabilityReport {
    pub scenario: String,
    /// The plant the scenario flies (`analytic`, `mujoco`, `rigid`); the one linearised is
    /// the rigid-body plant, with the law declared its motors and rate loop.
    pub scenario_plant: PlantKind,
    pub control_period_s: f64,
    pub motor_time_constant_s: f64,
    pub state_len: usize,
    /// `‖Φ(x*) - x*‖∞` at the hover found.
    pub fixed_point_residual: f64,
    /// The largest eigenvalue magnitude, the eigenvalue, and its frequency [Hz].
    pub spectral_radius: f64,
    pub eigenvalue: Eigenvalue,
    pub frequency_hz: f64,
    /// The state components that the dominant mode moves most, with their relative magnitude.
    pub mode: Vec<(String, f64)>,
    pub margins: Vec<GainMargin>,
}

/// `s` as `--plant rigid` flies it: the plant linearised is always the rigid one, so the law is
/// declared its motors and rate loop (`Scenario::law_spec`) even where the scenario flies the
/// analytic plant, which has neither (declared 0 there, the law would not know the lag the
/// linearised plant has).
fn on_rigid_plant(s: &Scenario) -> Scenario {
    let mut r = s.clone();
    if r.plant.kind == PlantKind::Analytic {
        r.plant.kind = PlantKind::Rigid;
    }
    r
}

/// The largest eigenvalue magnitude of `s`'s linearised loop.
pub fn spectral_radius(s: &Scenario) -> Result<f64, String> {
    let map = ClosedLoopMap::new(s)?;
    let (x, _) = map.fixed_point()?;
    Ok(dominant_eigenvalue(&map.jacobian(&x)?)?.magnitude())
}

/// The factor on `gain` at which the spectral radius crosses 1 (see [`GainMargin::factor`]).
fn margin(s: &Scenario, gain: &str, rho1: f64) -> Result<Option<f64>, String> {
    let set = |f: f64| -> Result<f64, String> {
        let mut t = s.clone();
        let g = &mut t.controller.gains;
        let k = match gain {
            "k_l" => &mut g.k_l,
            "k_c" => &mut g.k_c,
            "k_x" => &mut g.k_x,
            _ => &mut g.k_y,
        };
        *k *= f;
        spectral_radius(&t)
    };
    let unstable = |rho: f64| !(rho < 1.0);
    // walk from 1 away (up when stable, down when not) until the verdict changes, then bisect
    let step: f64 = if unstable(rho1) { 1.0 / 1.25 } else { 1.25 };
    let (mut inside, mut f) = (1.0, step);
    while (f.ln().abs()) <= MARGIN_SEARCH.ln() + 1e-9 {
        let rho = set(f).unwrap_or(f64::INFINITY);
        if unstable(rho) != unstable(rho1) {
            let mut outside = f;
            for _ in 0..12 {
                let mid = (inside * outside).sqrt();
                let r = set(mid).unwrap_or(f64::INFINITY);
                if unstable(r) == unstable(rho1) {
                    inside = mid;
                } else {
                    outside = mid;
                }
            }
            return Ok(Some((inside * outside).sqrt()));
        }
        inside = f;
        f *= step;
    }
    Ok(None)
}

/// Linearise `s`'s sampled closed loop about its hover: the dominant eigenvalue, its mode, and
/// the gain margin of each UDE bandwidth.
pub fn analyse(s: &Scenario) -> Result<StabilityReport, String> {
    let map = ClosedLoopMap::new(s)?;
    let (x, residual) = map.fixed_point()?;
    let j = map.jacobian(&x)?;
    let l = dominant_eigenvalue(&j)?;

    let labels = map.labels();
    let mags = eigenvector_magnitudes(&j, l);
    let mut mode: Vec<(String, f64)> = labels.into_iter().zip(mags).collect();
    mode.sort_by(|a, b| b.1.total_cmp(&a.1));
    mode.truncate(5);
    let rho = l.magnitude();
    let params = s.law_spec().ude_params();
    let (g, u) = (params.gains, params.gains_in_use());
    let mut margins = Vec::new();
    for (name, value, in_use) in [
        ("k_l", g.k_l, u.k_l),
        ("k_c", g.k_c, u.k_c),
        ("k_x", g.k_x, u.k_x),
        ("k_y", g.k_y, u.k_y),
    ] {
        let factor = if value > 0.0 {
            margin(s, name, rho)?
        } else {
            None
        };
        margins.push(GainMargin {
            gain: name.into(),
            value,
            in_use,
            factor,
        });
    }
    Ok(StabilityReport {
        scenario: s.name.clone(),
        scenario_plant: s.plant.kind,
        control_period_s: s.control_period_s,
        motor_time_constant_s: s.plant.airframe.motor_time_constant,
        state_len: map.len(),
        fixed_point_residual: residual,
        spectral_radius: rho,
        eigenvalue: l,
        frequency_hz: l.frequency_hz(s.control_period_s),
        mode,
        margins,
    })
}

impl StabilityReport {
    /// The report as `qsls stability` prints it.
    pub fn text(&self) -> String {
        let mut o = String::new();
        let verdict = if self.spectral_radius < 1.0 {
            "stable"
        } else {
            "UNSTABLE"
        };
        o += &format!(
            "{}: the sampled closed loop about its hover, linearised on the rigid-body plant\n",
            self.scenario
        );
        if self.scenario_plant == PlantKind::Analytic {
            o += "  (the scenario flies the analytic plant, which has no rate loop or motors: the law is declared the rigid plant's, as --plant rigid flies it)\n";
        }
        o += &format!(
            "  control period {} s, motor time constant {} s, {} state numbers, fixed-point residual {:.1e}\n",
            self.control_period_s,
            self.motor_time_constant_s,
            self.state_len,
            self.fixed_point_residual
        );
        o += &format!(
            "largest eigenvalue magnitude {:.6} ({verdict}): lambda = {:.6} {} {:.6}i, {:.3} Hz\n",
            self.spectral_radius,
            self.eigenvalue.re,
            if self.eigenvalue.im < 0.0 { "-" } else { "+" },
            self.eigenvalue.im.abs(),
            self.frequency_hz
        );
        o += "its mode (largest components, relative):";
        for (name, m) in &self.mode {
            o += &format!(" {name} {m:.2}");
        }
        o += "\ngain margins (the factor on each UDE bandwidth at which that magnitude reaches 1):\n";
        for m in &self.margins {
            let f = match m.factor {
                _ if m.value == 0.0 => "unused (0)".to_string(),
                Some(f) => format!("{f:.3}"),
                None if self.spectral_radius < 1.0 => {
                    format!("> {MARGIN_SEARCH} (stable up to that factor)")
                }
                None => format!("none down to 1/{MARGIN_SEARCH} makes it stable"),
            };
            o += &format!(
                "  {} = {} ({:.4} in use after the gain schedule): {f}\n",
                m.gain, m.value, m.in_use
            );
        }
        o
    }
}
