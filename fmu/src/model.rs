//! The FMU's model: how FMI variables map to the controller's measurement, reference and
//! command, and how the law is sampled inside `fmi2DoStep`. No FMI plumbing here.

use crate::variables::{
    Bind, Causality, Index, InvalidInput, ReferenceSource, Variability, Variables, variables,
};
use controller::state::{StateReader, StateWriter};
use controller::trajectory::feasibility_p;
use controller::{
    ControlError, Controller, LawSpec, Measurement, Trajectory, TrajectoryKind, TrajectoryPoint,
    TrajectorySpec,
};
use nalgebra::Vector3;
use qsls_fmi::description::ModelInfo;
pub use qsls_fmi::model::{FmuModel, Phase, StepFailure};
use std::sync::Arc;

pub use controller::math::{attitude_from_quaternion, quaternion_from_attitude};

/// How close (in control periods) a step's end may come to a grid point and still leave it
/// to the next step.
pub const GRID_TOLERANCE: f64 = 1e-6;

/// Values of every variable, the controller, and the sampling clock.
#[derive(Clone, Debug)]
pub struct Model {
    /// The variable table (one per process).
    pub vars: &'static Variables,
    /// Value of each variable, by value reference (Integers stored exactly as f64).
    pub values: Vec<f64>,
    /// What the law was built from (the believed model serves `P(t)`).
    pub spec: LawSpec,
    /// The law `controller.law` names (one implementation of each law serves the simulators
    /// and the FMU; this only holds it).
    pub controller: Box<dyn Controller>,
    builtin: Option<Arc<dyn Trajectory>>,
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
        let spec = LawSpec::default();
        Model {
            vars,
            values,
            controller: spec.build(),
            spec,
            builtin: None,
            t0: 0.0,
            time: 0.0,
            next_sample: 0,
        }
    }

    fn ix(&self) -> &'static Index {
        &self.vars.index
    }

    fn v3(&self, vr: [usize; 3]) -> Vector3<f64> {
        Vector3::new(self.values[vr[0]], self.values[vr[1]], self.values[vr[2]])
    }

    fn a3(&self, vr: [usize; 3]) -> [f64; 3] {
        vr.map(|i| self.values[i])
    }

    fn put3(&mut self, vr: [usize; 3], v: Vector3<f64>) {
        for i in 0..3 {
            self.values[vr[i]] = v[i];
        }
    }

    /// Write values already checked with `qsls_fmi::model::check_set`; tunables take effect at once
    /// (the law is rebuilt from the new spec and keeps its state).
    /// On error nothing is changed.
    pub fn apply_set(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        let tunable = vrs
            .iter()
            .any(|&vr| self.vars.list[vr as usize].variability == Variability::Tunable);
        // the old values, kept only where a tunable's rebuild could fail and must be undone
        let before: Vec<(usize, f64)> = if tunable {
            vrs.iter()
                .map(|&vr| (vr as usize, self.values[vr as usize]))
                .collect()
        } else {
            Vec::new()
        };
        for (&vr, &v) in vrs.iter().zip(values) {
            self.values[vr as usize] = v;
        }
        if tunable && self.builtin.is_some() {
            let rebuilt = self.law_spec().and_then(|spec| {
                let mut c = spec.build();
                c.restore_state(&self.controller.save_state())?;
                Ok((spec, c))
            });
            match rebuilt {
                Ok((spec, c)) => (self.spec, self.controller) = (spec, c),
                Err(e) => {
                    // in reverse, so a reference set twice gets its first old value back
                    for &(i, v) in before.iter().rev() {
                        self.values[i] = v;
                    }
                    return Err(e);
                }
            }
        }
        Ok(())
    }

    /// The law's spec from the parameters' values, through each variable's binding.
    pub fn law_spec(&self) -> Result<LawSpec, String> {
        let mut spec = LawSpec::default();
        for (v, value) in self.vars.list.iter().zip(&self.values) {
            if let Some(bind) = &v.bind {
                bind.write(&mut spec, *value)
                    .map_err(|e| format!("{} = {e}", v.name))?;
            }
        }
        // the law is declared the FMU's own control period (the gain schedule reads it)
        spec.options.control_period_s = Some(self.period());
        spec.validate()?;
        Ok(spec)
    }

    /// The built-in reference from the `trajectory.*` parameters.
    pub fn trajectory_spec(&self) -> Result<TrajectorySpec, String> {
        let ix = self.ix();
        let kind = TrajectoryKind::try_from(self.values[ix.trajectory_kind] as i64)
            .map_err(|e| format!("trajectory.kind = {e}"))?;
        Ok(TrajectorySpec::from_parts(
            kind,
            self.a3(ix.trajectory_offset),
            self.a3(ix.trajectory_velocity),
            self.values[ix.trajectory_speed],
        ))
    }

    fn reference_source(&self) -> Result<ReferenceSource, String> {
        ReferenceSource::try_from(self.values[self.ix().reference_source] as i64)
            .map_err(|e| format!("reference.source = {e}"))
    }

    /// Freeze the fixed parameters and compute the initial outputs from the current inputs.
    fn initialize_at(&mut self, t0: f64) -> Result<(), String> {
        self.spec = self.law_spec()?;
        self.controller = self.spec.build();
        self.builtin = Some(Arc::from(self.trajectory_spec()?.build()));
        self.t0 = t0;
        self.time = t0;
        self.next_sample = 0;
        self.invalid_input()?;
        // Outputs after initialisation: the command the first sample will give for these
        // inputs. A master may not have transferred its data yet (inputs at their start values,
        // or zero): where the inputs are not a measurement, the outputs keep their start values
        // and the first sample says what is wrong.
        let mut preview = self.clone();
        if preview.sample(t0).is_ok() {
            // (the sample counts stay: the preview is not a sample)
            let ix = self.ix();
            let outputs: Vec<usize> = (0..self.values.len())
                .filter(|&i| {
                    self.vars.list[i].causality == Causality::Output
                        && i != ix.samples
                        && i != ix.held_samples
                })
                .collect();
            for i in outputs {
                self.values[i] = preview.values[i];
            }
        }
        Ok(())
    }

    /// Restore the derived objects after the values were replaced (FMU state restore): once
    /// initialised, the law from the parameters (before, the default law, as [`Model::new`]
    /// holds it), its state from `controller_state`.
    pub fn rebuild(&mut self, initialized: bool, controller_state: &[u8]) -> Result<(), String> {
        (self.spec, self.builtin) = if initialized {
            let builtin: Arc<dyn Trajectory> = Arc::from(self.trajectory_spec()?.build());
            (self.law_spec()?, Some(builtin))
        } else {
            (LawSpec::default(), None)
        };
        self.controller = self.spec.build();
        self.controller.restore_state(controller_state)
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

    fn reference(&self, t: f64) -> Result<TrajectoryPoint, String> {
        let ix = self.ix();
        Ok(match self.reference_source()? {
            ReferenceSource::Inputs => TrajectoryPoint {
                p: ix.reference.map(|vr| self.v3(vr)),
            },
            ReferenceSource::Builtin => match &self.builtin {
                Some(b) => b.sample(t),
                None => self.trajectory_spec()?.build().sample(t),
            },
        })
    }

    fn invalid_input(&self) -> Result<InvalidInput, String> {
        InvalidInput::try_from(self.values[self.ix().invalid_input] as i64)
            .map_err(|e| format!("control.invalid_input = {e}"))
    }

    /// One control sample at `t`: the law on the current inputs, outputs written. Inputs that
    /// are not a measurement (a quaternion of norm 0, the load at the quadrotor) are an error,
    /// or, with `control.invalid_input = hold`, leave the outputs as they were.
    fn sample(&mut self, t: f64) -> Result<(), String> {
        let hold = self.invalid_input()? == InvalidInput::Hold;
        let held = |model: &mut Self| {
            let i = model.ix().held_samples;
            model.values[i] += 1.0;
            Ok(())
        };
        let m = match self.measurement() {
            Ok(m) => m,
            Err(_) if hold => return held(self),
            Err(e) => return Err(e),
        };
        let reference = self.reference(t)?;
        let out = match self.controller.update(t, &m, &reference) {
            Ok(out) => out,
            Err(ControlError::CableDegenerate) if hold => return held(self),
            Err(e) => return Err(format!("control law at t = {t} s: {e}")),
        };
        let ix = self.ix();
        let d = &out.diagnostics;
        self.values[ix.thrust] = out.command.thrust;
        self.put3(ix.body_rates, out.command.body_rates);
        self.put3(ix.e_p, d.e_p);
        self.values[ix.e_p_norm] = d.e_p.norm();
        // the UDE estimates; 0 under the geometric law, which has no estimator
        let ude = d.law.ude().copied().unwrap_or_default();
        self.put3(ix.delta_l_hat, ude.delta_l_hat);
        self.put3(ix.delta_c_hat, ude.delta_c_hat);
        self.put3(ix.n_d, d.n_d);
        self.values[ix.t_x] = d.law.tension_demand();
        // the parameters the law used (the told ones under the geometric law)
        let (m_l, ell, measured) = match d.law.ude() {
            Some(u) => (u.m_l, u.ell, u.ell_measured),
            None => (self.spec.model.m_l, self.spec.model.ell, false),
        };
        self.values[ix.m_l] = m_l;
        self.values[ix.ell] = ell;
        self.values[ix.ell_measured] = measured as u8 as f64;
        let p = feasibility_p(&reference, &self.spec.model);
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

/// The format of [`FmuModel::save_extra`]: the sampling clock and the controller's own state.
const EXTRA_VERSION: u32 = 1;

impl FmuModel for Model {
    type Bind = Bind;

    fn info() -> &'static ModelInfo {
        crate::description::info()
    }
    fn variables() -> &'static qsls_fmi::variables::Variables<Bind> {
        &variables().table
    }
    fn described() -> &'static qsls_fmi::description::Described {
        crate::description::described()
    }
    fn described3() -> &'static qsls_fmi::description::Described {
        crate::description::described3()
    }
    fn new() -> Self {
        Model::new()
    }
    fn values(&self) -> &[f64] {
        &self.values
    }
    fn apply_set(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        Model::apply_set(self, vrs, values)
    }
    fn set_start_time(&mut self, t0: f64) {
        (self.t0, self.time) = (t0, t0);
    }
    fn start_time(&self) -> f64 {
        self.t0
    }
    fn time(&self) -> f64 {
        self.time
    }
    fn initialize(&mut self) -> Result<(), String> {
        self.initialize_at(self.t0)
    }
    fn grid(&self) -> (&'static str, f64) {
        ("control.period", self.period())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), StepFailure> {
        Model::do_step(self, t, h)
    }
    /// `t0`, `time`, the index of the next sample, then the controller's `save_state`.
    fn save_extra(&self) -> Vec<u8> {
        let mut w = StateWriter::new("controller-fmu", EXTRA_VERSION);
        w.f64(self.t0);
        w.f64(self.time);
        w.u64(self.next_sample);
        let law = self.controller.save_state();
        w.u32(law.len() as u32);
        w.bytes.extend_from_slice(&law);
        w.finish()
    }
    fn restore(values: Vec<f64>, extra: &[u8], initialized: bool) -> Result<Self, String> {
        let mut r = StateReader::new(extra, "controller-fmu", EXTRA_VERSION)?;
        let mut model = Model::new();
        model.values = values;
        model.t0 = r.f64()?;
        model.time = r.f64()?;
        model.next_sample = r.u64()?;
        let n = r.u32()? as usize;
        let law = r.take(n)?;
        r.finish()?;
        model.rebuild(initialized, law)?;
        Ok(model)
    }
}
