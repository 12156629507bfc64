//! The plant FMU's model: the command and external forces in, the plant (the same
//! `qsls::plant::AnyPlant` that `qsls run --plant` flies) stepped on its own grid inside
//! `fmi2DoStep`, the measured state out. No FMI plumbing here.

use crate::variables::{Bind, Index, PlantSpec, Variables, variables};
use controller::math::quaternion_from_attitude;
use controller::state::{StateReader, StateWriter};
use controller::{Command, Measurement};
use nalgebra::Vector3;
use qsls::disturbance::Disturbances;
use qsls::plant::analytic::PaperPlant;
use qsls::plant::config::PlantKind;
use qsls::plant::{AnyPlant, ExternalForces, Plant, StepReport};
use qsls_fmi::description::ModelInfo;
pub use qsls_fmi::model::{FmuModel, Phase, StepFailure};

/// How close (in physics steps) a communication step's end may come to a grid point and still
/// leave it to the next step (as the controller FMU's control grid).
pub const GRID_TOLERANCE: f64 = 1e-6;

/// The plant and its disturbances, once initialised.
#[derive(Clone)]
pub struct Running {
    pub plant: AnyPlant,
    pub disturbances: Disturbances,
    pub last: StepReport,
}

/// Values of every variable, the plant, and its clock.
#[derive(Clone)]
pub struct PlantModel {
    pub vars: &'static Variables,
    pub values: Vec<f64>,
    /// What the plant was built from.
    pub spec: PlantSpec,
    /// None until `fmi2ExitInitializationMode`.
    pub running: Option<Running>,
    /// `startTime` [s] and the current communication point [s].
    pub t0: f64,
    pub time: f64,
    /// Index `k` of the next physics step, at `t0 + k · dt`.
    pub next_step: u64,
}

impl PlantModel {
    fn ix(&self) -> &'static Index {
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

    /// The spec from the parameters' values, through each variable's binding, validated as a
    /// scenario's plant is.
    pub fn plant_spec(&self) -> Result<PlantSpec, String> {
        let mut spec = PlantSpec::paper();
        for (v, value) in self.vars.list.iter().zip(&self.values) {
            if let Some(bind) = &v.bind {
                bind.write(&mut spec, *value)
                    .map_err(|e| format!("{} = {e}", v.name))?;
            }
        }
        spec.plant
            .model
            .validate()
            .map_err(|e| format!("model: {e}"))?;
        spec.plant.airframe.validate()?;
        spec.plant.rate_loop.validate()?;
        spec.disturbance.validate()?;
        spec.initial.validate()?;
        Ok(spec)
    }

    /// The plant and disturbances of `spec`, at their initial state.
    fn start(spec: &PlantSpec) -> Result<Running, String> {
        let plant =
            AnyPlant::build(&spec.plant, &spec.initial, spec.dt).map_err(|e| e.to_string())?;
        Ok(Running {
            plant,
            disturbances: Disturbances::new(&spec.disturbance),
            last: StepReport::default(),
        })
    }

    /// The initial state of `spec`'s plant, without building it (no MuJoCo needed): what the
    /// outputs show before initialisation, so that a master that reads them before it
    /// initialises the controller passes it a valid measurement.
    fn initial_measurement(spec: &PlantSpec) -> Measurement {
        match spec.plant.kind {
            PlantKind::Analytic => {
                PaperPlant::new(spec.plant.model, &spec.initial.state(), spec.dt).measurement()
            }
            PlantKind::Rigid | PlantKind::Mujoco => {
                spec.plant.rigid_initial_state(&spec.initial).measurement()
            }
        }
    }

    /// Write the plant's state and last report to the outputs.
    fn write_outputs(&mut self) {
        let (m, last): (Measurement, StepReport) = match &self.running {
            Some(run) => (run.plant.measurement(), run.last),
            None => match self.plant_spec() {
                Ok(spec) => (Self::initial_measurement(&spec), StepReport::default()),
                Err(_) => return,
            },
        };
        let ix = self.ix();
        self.put3(ix.load_position, m.load_position);
        self.put3(ix.load_velocity, m.load_velocity);
        self.put3(ix.quad_position, m.quad_position);
        self.put3(ix.quad_velocity, m.quad_velocity);
        let q = quaternion_from_attitude(&m.attitude);
        for (k, &vr) in ix.attitude.iter().enumerate() {
            self.values[vr] = q[k];
        }
        self.values[ix.tension] = last.tension;
        self.values[ix.slack] = if last.slack { 1.0 } else { 0.0 };
    }

    /// The held inputs: the command and the external forces.
    fn inputs(&self) -> (Command, ExternalForces) {
        let ix = self.ix();
        (
            Command {
                thrust: self.values[ix.thrust],
                body_rates: self.v3(ix.body_rates),
            },
            ExternalForces {
                load: self.v3(ix.load_force),
                quad: self.v3(ix.quad_force),
            },
        )
    }

    /// `fmi2DoStep(t, h)`: one physics step at every grid point `t0 + k·dt` in `[t, t + h)`,
    /// the inputs held at their values set at `t`, the Brownian disturbance and the external
    /// forces applied as `qsls run` applies them. A grid point within [`GRID_TOLERANCE`] steps
    /// of `t + h` belongs to the next step.
    fn step_to(&mut self, t: f64, h: f64) -> Result<(), StepFailure> {
        let dt = self.spec.dt;
        let end = t + h;
        let (command, external) = self.inputs();
        let (t0, mut k) = (self.t0, self.next_step);
        let Some(run) = &mut self.running else {
            return Err(StepFailure {
                reached: t,
                message: "the plant is not initialised".into(),
            });
        };
        loop {
            let tk = t0 + k as f64 * dt;
            if tk >= end - GRID_TOLERANCE * dt {
                break;
            }
            let mut forces = run.disturbances.forces(tk - t0, dt);
            forces.load += external.load;
            forces.quad += external.quad;
            run.last = run.plant.step(&command, &forces);
            k += 1;
            if let Some(field) = run.plant.measurement().first_non_finite() {
                self.next_step = k;
                self.time = tk + dt;
                return Err(StepFailure {
                    reached: tk,
                    message: format!("the plant state is no longer finite ({field})"),
                });
            }
        }
        self.next_step = k;
        self.time = end;
        self.write_outputs();
        Ok(())
    }
}

/// The format of [`FmuModel::save_extra`].
const EXTRA_VERSION: u32 = 1;

impl FmuModel for PlantModel {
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
        let vars = variables();
        let mut model = PlantModel {
            vars,
            values: vars.list.iter().map(|v| v.start).collect(),
            spec: PlantSpec::paper(),
            running: None,
            t0: 0.0,
            time: 0.0,
            next_step: 0,
        };
        model.write_outputs();
        model
    }
    fn values(&self) -> &[f64] {
        &self.values
    }
    /// Parameters are all Fixed: only inputs change while running, and they act at the next
    /// step. Before initialisation the outputs follow the initial state the parameters set.
    fn apply_set(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        for (&vr, &v) in vrs.iter().zip(values) {
            self.values[vr as usize] = v;
        }
        if self.running.is_none() {
            self.write_outputs();
        }
        Ok(())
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
    /// Build the plant from the parameters; the outputs are its initial state.
    fn initialize(&mut self) -> Result<(), String> {
        self.spec = self.plant_spec()?;
        self.running = Some(Self::start(&self.spec)?);
        self.next_step = 0;
        self.time = self.t0;
        self.write_outputs();
        Ok(())
    }
    fn grid(&self) -> (&'static str, f64) {
        ("plant.dt", self.spec.dt)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), StepFailure> {
        self.step_to(t, h)
    }
    /// `t0`, `time`, the next step's index, then, once running, the plant's and the
    /// disturbances' states and the last step's report.
    fn save_extra(&self) -> Vec<u8> {
        let mut w = StateWriter::new("plant-fmu", EXTRA_VERSION);
        w.f64(self.t0);
        w.f64(self.time);
        w.u64(self.next_step);
        match &self.running {
            None => w.u8(0),
            Some(run) => {
                w.u8(1);
                let plant = run.plant.save_state();
                w.u32(plant.len() as u32);
                w.bytes.extend_from_slice(&plant);
                run.disturbances.save_state(&mut w);
                w.f64(run.last.tension);
                w.u8(run.last.slack as u8);
                w.u8(run.last.saturated as u8);
            }
        }
        w.finish()
    }
    fn restore(values: Vec<f64>, extra: &[u8], initialized: bool) -> Result<Self, String> {
        let mut r = StateReader::new(extra, "plant-fmu", EXTRA_VERSION)?;
        let mut model = PlantModel::new();
        model.values = values;
        model.t0 = r.f64()?;
        model.time = r.f64()?;
        model.next_step = r.u64()?;
        let running = r.flag("plant")?;
        if running != initialized {
            return Err("state: the plant's presence does not match the instance state".into());
        }
        if running {
            model.spec = model.plant_spec()?;
            let mut run = Self::start(&model.spec)?;
            let n = r.u32()? as usize;
            run.plant
                .restore_state(r.take(n)?)
                .map_err(|e| e.to_string())?;
            run.disturbances.restore_state(&mut r)?;
            run.last = StepReport {
                tension: r.f64()?,
                slack: r.u8()? != 0,
                saturated: r.u8()? != 0,
            };
            model.running = Some(run);
        }
        r.finish()?;
        Ok(model)
    }
}
