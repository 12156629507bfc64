//! The FMU's model: how FMI variables map to the controller's measurement, reference and
//! command, and how the law is sampled inside `fmi2DoStep`. No FMI plumbing here.

use crate::variables::{Causality, Index, Kind, Variability, Variables, variables};
use controller::trajectory::{ConstantSpeed, FigureEight, Hover, Line, Viviani, feasibility_p};
use controller::ude::{NumericalDerivatives, UdeFilters};
use controller::{
    CableFeedforward, ControlError, ControlOutput, Controller, DerivativeModel, Gains,
    GeometricController, GeometricGains, GeometricParams, LawOptions, Measurement, ModelParams,
    Trajectory, TrajectoryPoint, UdeController, UdeParams,
};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// The rotation matrix of an attitude quaternion `[w, x, y, z]` (body to inertial), normalised.
/// Hosts that compare against the in-process controller must use this same conversion.
pub fn attitude_from_quaternion(q: [f64; 4]) -> Result<Matrix3<f64>, String> {
    let quat = Quaternion::new(q[0], q[1], q[2], q[3]);
    let norm = quat.norm();
    if !(norm.is_finite() && norm > 1e-9) {
        return Err(format!(
            "quad.attitude {q:?} is not a rotation (norm {norm})"
        ));
    }
    Ok(*UnitQuaternion::from_quaternion(quat)
        .to_rotation_matrix()
        .matrix())
}

/// The quaternion `[w, x, y, z]` of a rotation matrix.
pub fn quaternion_from_attitude(r: &Matrix3<f64>) -> [f64; 4] {
    let q = UnitQuaternion::from_matrix(r);
    [q.w, q.i, q.j, q.k]
}

/// The built-in reference (`trajectory.*` parameters).
#[derive(Clone, Debug)]
enum Builtin {
    Hover(Hover),
    Line(Line),
    Lissajous(ConstantSpeed<Viviani>),
    FigureEight(ConstantSpeed<FigureEight>),
}

impl Builtin {
    fn sample(&self, t: f64) -> TrajectoryPoint {
        match self {
            Builtin::Hover(x) => x.sample(t),
            Builtin::Line(x) => x.sample(t),
            Builtin::Lissajous(x) => x.sample(t),
            Builtin::FigureEight(x) => x.sample(t),
        }
    }
}

/// The law the FMU runs (`controller.law`). One implementation of each law serves the
/// simulators and the FMU; this only chooses between them.
#[derive(Clone, Debug)]
pub enum Law {
    Ude(UdeController),
    Geometric(GeometricController),
}

impl Law {
    fn update(
        &mut self,
        t: f64,
        m: &Measurement,
        r: &TrajectoryPoint,
    ) -> Result<ControlOutput, ControlError> {
        match self {
            Law::Ude(c) => c.update(t, m, r),
            Law::Geometric(c) => c.update(t, m, r),
        }
    }
    /// The masses and cable length the law believes.
    pub fn model(&self) -> &ModelParams {
        match self {
            Law::Ude(c) => &c.params.model,
            Law::Geometric(c) => &c.params.model,
        }
    }
    /// The UDE filter states (state the UDE law carries between samples).
    pub fn filters(&self) -> Option<&UdeFilters> {
        match self {
            Law::Ude(c) => c.filters(),
            Law::Geometric(_) => None,
        }
    }
    /// The `ude-numdiff` differentiator's states (the rest of the UDE law's state).
    pub fn numerical(&self) -> Option<&NumericalDerivatives> {
        match self {
            Law::Ude(c) => c.numerical(),
            Law::Geometric(_) => None,
        }
    }
}

/// How close (in control periods) a step's end may come to a grid point and still leave it
/// to the next step.
pub const GRID_TOLERANCE: f64 = 1e-6;

/// Why a step stopped early.
#[derive(Clone, Debug, PartialEq)]
pub struct StepFailure {
    /// The time up to which the step succeeded [s].
    pub reached: f64,
    pub message: String,
}

/// Whether the experiment is initialised (fixed parameters frozen).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Configuring,
    Running,
}

/// Values of every variable, the controller, and the sampling clock.
#[derive(Clone, Debug)]
pub struct Model {
    pub vars: Variables,
    /// Value of each variable, by value reference (Integers stored exactly as f64).
    pub values: Vec<f64>,
    pub controller: Law,
    builtin: Option<Builtin>,
    /// `startTime` [s].
    pub t0: f64,
    /// Current communication point [s].
    pub time: f64,
    /// Index `k` of the next control sample at `t0 + k · period`.
    pub next_sample: u64,
}

impl Default for Model {
    fn default() -> Self {
        Self::new()
    }
}

impl Model {
    /// Every variable at its start value.
    pub fn new() -> Self {
        let vars = variables();
        let values = vars.list.iter().map(|v| v.start).collect();
        Model {
            vars,
            values,
            controller: Law::Ude(UdeController::new(UdeParams::default())),
            builtin: None,
            t0: 0.0,
            time: 0.0,
            next_sample: 0,
        }
    }

    fn ix(&self) -> &Index {
        &self.vars.index
    }

    fn v3(&self, vr: [usize; 3]) -> Vector3<f64> {
        Vector3::new(self.values[vr[0]], self.values[vr[1]], self.values[vr[2]])
    }

    fn put3(&mut self, vr: [usize; 3], v: Vector3<f64>) {
        for i in 0..3 {
            self.values[vr[i]] = v[i];
        }
    }

    /// Check that `vr` exists and has type `kind`.
    pub fn check_vr(&self, vr: u32, kind: Kind) -> Result<usize, String> {
        let i = vr as usize;
        match self.vars.list.get(i) {
            None => Err(format!(
                "unknown value reference {vr} (the model has 0..{})",
                self.vars.list.len() - 1
            )),
            Some(v) if v.kind != kind => Err(format!(
                "value reference {vr} ({}) is {:?}, not {kind:?}",
                v.name, v.kind
            )),
            Some(_) => Ok(i),
        }
    }

    /// Check that `value` may be written to `vr` now; nothing is written.
    pub fn check_set(
        &self,
        vr: u32,
        kind: Kind,
        value: f64,
        phase: Phase,
    ) -> Result<usize, String> {
        let i = self.check_vr(vr, kind)?;
        let v = &self.vars.list[i];
        match (v.causality, v.variability, phase) {
            (Causality::Output, _, _) => {
                return Err(format!("{} is an output and cannot be set", v.name));
            }
            (Causality::Parameter, Variability::Fixed, Phase::Running) => {
                return Err(format!(
                    "{} is a fixed parameter: set it before fmi2ExitInitializationMode",
                    v.name
                ));
            }
            _ => {}
        }
        if kind == Kind::Integer && value.fract() != 0.0 {
            return Err(format!("{} must be a whole number, got {value}", v.name));
        }
        v.check(value)?;
        Ok(i)
    }

    /// Write values already checked with [`Model::check_set`]; tunables take effect at once.
    pub fn apply_set(&mut self, vrs: &[u32], values: &[f64]) {
        let mut tunable = false;
        for (&vr, &v) in vrs.iter().zip(values) {
            self.values[vr as usize] = v;
            tunable |= self.vars.list[vr as usize].variability == Variability::Tunable;
        }
        if tunable && self.builtin.is_some() {
            let (gains, geometric) = (self.gains(), self.geometric_gains());
            let yaw_d = self.values[self.ix().yaw_d];
            match &mut self.controller {
                Law::Ude(c) => (c.params.gains, c.params.yaw_d) = (gains, yaw_d),
                Law::Geometric(c) => (c.params.gains, c.params.yaw_d) = (geometric, yaw_d),
            }
        }
    }

    fn gains(&self) -> Gains {
        let g = self.ix().gains.map(|vr| self.values[vr]);
        Gains {
            k_p: g[0],
            k_2: g[1],
            k_n: g[2],
            k_omega: g[3],
            k_psi: g[4],
            k_omega_q: g[5],
            k_l: g[6],
            k_c: g[7],
            k_x: g[8],
            k_y: g[9],
        }
    }

    fn geometric_gains(&self) -> GeometricGains {
        let g = self.ix().geometric_gains.map(|vr| self.values[vr]);
        GeometricGains {
            k_x: g[0],
            k_v: g[1],
            k_q: g[2],
            k_omega: g[3],
            k_r: g[4],
        }
    }

    /// The law chosen by `controller.law`, built from the variables, with no state.
    fn build_law(&self) -> Law {
        let p = self.ude_params();
        if self.values[self.ix().law] == 1.0 {
            Law::Geometric(GeometricController::new(GeometricParams {
                model: p.model,
                gains: self.geometric_gains(),
                yaw_d: p.yaw_d,
            }))
        } else {
            Law::Ude(UdeController::new(p))
        }
    }

    /// The UDE law's parameters from the variables (the model and yaw also serve the geometric law).
    pub fn ude_params(&self) -> UdeParams {
        let ix = self.ix();
        let val = |vr: usize| self.values[vr];
        UdeParams {
            model: ModelParams {
                m_q: val(ix.m_q),
                m_l: val(ix.m_l),
                ell: val(ix.ell),
                g: val(ix.g),
            },
            gains: self.gains(),
            options: LawOptions {
                // the variable's range (0..=3) was checked when it was set
                derivatives: DerivativeModel::ALL[val(ix.option_derivatives) as usize],
                numdiff_cutoff_hz: val(ix.option_numdiff_cutoff),
                cable_feedforward: if val(ix.option_cable_feedforward) == 1.0 {
                    CableFeedforward::KN
                } else {
                    CableFeedforward::Unit
                },
            },
            yaw_d: val(ix.yaw_d),
        }
    }

    fn build_builtin(&self) -> Builtin {
        let ix = self.ix();
        let offset = self.v3(ix.trajectory_offset);
        let speed = self.values[ix.trajectory_speed];
        match self.values[ix.trajectory_kind] as i64 {
            0 => Builtin::Hover(Hover { position: offset }),
            1 => Builtin::Line(Line {
                start: offset,
                velocity: self.v3(ix.trajectory_velocity),
            }),
            3 => Builtin::FigureEight(ConstantSpeed::new(FigureEight, speed, offset)),
            _ => Builtin::Lissajous(ConstantSpeed::new(Viviani, speed, offset)),
        }
    }

    /// Freeze the fixed parameters and compute the initial outputs from the current inputs.
    pub fn initialize(&mut self, t0: f64) -> Result<(), String> {
        self.controller = self.build_law();
        self.builtin = Some(self.build_builtin());
        self.t0 = t0;
        self.time = t0;
        self.next_sample = 0;
        // Outputs after initialisation: the command the first sample will give for these inputs.
        let mut preview = self.clone();
        preview.sample(t0)?;
        // (the sample count stays: the preview is not a sample)
        let outputs: Vec<usize> = (0..self.values.len())
            .filter(|&i| self.vars.list[i].causality == Causality::Output && i != self.ix().samples)
            .collect();
        for i in outputs {
            self.values[i] = preview.values[i];
        }
        Ok(())
    }

    /// Restore the derived objects after the values were replaced (FMU state restore).
    pub fn rebuild(
        &mut self,
        initialized: bool,
        filters: Option<UdeFilters>,
        numerical: Option<NumericalDerivatives>,
    ) {
        self.controller = self.build_law();
        if let Law::Ude(c) = &mut self.controller {
            c.set_filters(filters);
            c.set_numerical(numerical);
        }
        self.builtin = if initialized {
            Some(self.build_builtin())
        } else {
            None
        };
    }

    fn measurement(&self) -> Result<Measurement, String> {
        let ix = self.ix();
        let q = ix.attitude.map(|vr| self.values[vr]);
        Ok(Measurement {
            load_position: self.v3(ix.load_position),
            load_velocity: self.v3(ix.load_velocity),
            quad_position: self.v3(ix.quad_position),
            quad_velocity: self.v3(ix.quad_velocity),
            attitude: attitude_from_quaternion(q)?,
        })
    }

    fn reference(&self, t: f64) -> TrajectoryPoint {
        let ix = self.ix();
        if self.values[ix.reference_source] == 1.0 {
            TrajectoryPoint {
                p: ix.reference.map(|vr| self.v3(vr)),
            }
        } else {
            match &self.builtin {
                Some(b) => b.sample(t),
                None => self.build_builtin().sample(t),
            }
        }
    }

    /// One control sample at `t`: the law on the current inputs, outputs written.
    fn sample(&mut self, t: f64) -> Result<(), String> {
        let m = self.measurement()?;
        let reference = self.reference(t);
        let out = self
            .controller
            .update(t, &m, &reference)
            .map_err(|e| format!("control law at t = {t} s: {e}"))?;
        let ix = self.ix().clone();
        let d = &out.diagnostics;
        self.values[ix.thrust] = out.command.thrust;
        self.put3(ix.body_rates, out.command.body_rates);
        self.put3(ix.e_p, d.e_p);
        self.values[ix.e_p_norm] = d.e_p.norm();
        self.put3(ix.delta_l_hat, d.delta_l_hat);
        self.put3(ix.delta_c_hat, d.delta_c_hat);
        self.put3(ix.n_d, d.n_d);
        self.values[ix.t_x] = d.t_x;
        let p = feasibility_p(&reference, self.controller.model());
        self.values[ix.max_feasibility_p] = self.values[ix.max_feasibility_p].max(p);
        self.values[ix.samples] += 1.0;
        Ok(())
    }

    /// The control period [s].
    pub fn period(&self) -> f64 {
        self.values[self.ix().control_period]
    }

    /// `fmi2DoStep(t, h)`: update the law at every grid point `t0 + k·period` in `[t, t + h)`,
    /// the inputs held at their values set at `t`. A grid point within [`GRID_TOLERANCE`]
    /// periods of `t + h` belongs to the next step, so the round-off of a host's clock
    /// (`t += h`) never moves a sample.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), StepFailure> {
        let period = self.period();
        let end = t + h;
        loop {
            let tk = self.t0 + self.next_sample as f64 * period;
            if tk >= end - GRID_TOLERANCE * period {
                break;
            }
            if let Err(message) = self.sample(tk) {
                self.time = tk;
                return Err(StepFailure {
                    reached: tk,
                    message,
                });
            }
            self.next_sample += 1;
        }
        self.time = end;
        Ok(())
    }
}
