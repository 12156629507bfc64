//! `qsls._qsls`: the native half of the `qsls` Python package (the Python half, in
//! `pysrc/qsls/`, wraps it in typed functions and classes; `docs/python.md` is the API).
//!
//! Arrays cross in the paper's frame (`e3` down), SI units. A measurement is 21 numbers:
//! `p_L, v_L, p_Q, v_Q` (3 each) and the attitude `R` (body to inertial) row by row; a command
//! 4: the thrust `T` [N] and the body rates `ω_Q` [rad/s, body frame]. Every error is a
//! `qsls.Error` (a `ValueError`) carrying the message the CLI prints; runs and sweeps release
//! the GIL.

mod env;

use controller::trajectory::{DERIVS, Trajectory, TrajectoryPoint};
use controller::{Choice, Command, Diagnostics, LawKind, LawSpec, LawTerms, Measurement};
use nalgebra::{Matrix3, Vector3};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use qsls::plant::config::{InitialConfig, PlantConfig, PlantKind};
use qsls::plant::{AnyPlant, ExternalForces, Plant as _};
use qsls::scenario::{self, Overrides, Scenario};
use std::sync::Mutex;

pyo3::create_exception!(
    qsls,
    Error,
    PyValueError,
    "Bad input to qsls: a scenario, key, value or array it cannot use; the message names it."
);

fn err(e: impl std::fmt::Display) -> PyErr {
    Error::new_err(e.to_string())
}

/// The number of floats in a measurement and in a command.
const MEASUREMENT_LEN: usize = 21;
const COMMAND_LEN: usize = 4;

fn json_dumps(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<String> {
    py.import("json")?.call_method1("dumps", (obj,))?.extract()
}

/// `{key: value}` as the CLI's `--set key=<value as JSON>`.
fn sets_of(py: Python<'_>, set: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<String>> {
    let Some(d) = set else {
        return Ok(Vec::new());
    };
    d.iter()
        .map(|(k, v)| {
            Ok(format!(
                "{}={}",
                k.extract::<String>()?,
                json_dumps(py, &v)?
            ))
        })
        .collect()
}

/// `--plant` and `--controller` by name.
fn overrides_of(plant: Option<&str>, controller: Option<&str>) -> PyResult<Overrides> {
    Ok(Overrides {
        plant: plant.map(PlantKind::from_name).transpose().map_err(err)?,
        controller: controller
            .map(LawKind::from_name)
            .transpose()
            .map_err(err)?,
        ..Default::default()
    })
}

/// A scenario from a built-in name, a file path or a dict, with `set` and the overrides.
fn load(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    plant: Option<&str>,
    controller: Option<&str>,
    set: Option<&Bound<'_, PyDict>>,
) -> PyResult<Scenario> {
    let sets = sets_of(py, set)?;
    let overrides = overrides_of(plant, controller)?;
    if let Ok(name) = scenario.extract::<String>() {
        return scenario::load_with(&name, &sets, &overrides).map_err(err);
    }
    let text = json_dumps(py, scenario)?;
    let mut s = scenario::parse(&text, &sets).map_err(err)?;
    overrides.apply(&mut s);
    s.validate().map_err(err)?;
    Ok(s)
}

/// The built-in scenarios' names.
#[pyfunction]
fn scenarios() -> Vec<&'static str> {
    scenario::builtin_names()
}

/// A scenario (built-in name or file) with every default written out, as JSON text.
#[pyfunction]
#[pyo3(signature = (scenario, set=None))]
fn scenario_json(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    set: Option<&Bound<'_, PyDict>>,
) -> PyResult<String> {
    let s = load(py, scenario, None, None, set)?;
    serde_json::to_string(&s).map_err(err)
}

/// Fly a scenario: `(summary as JSON, column names, rows × columns array)`, every
/// `log_every`-th control step.
#[pyfunction]
#[pyo3(signature = (scenario, plant=None, controller=None, set=None, log_every=1))]
fn run<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    plant: Option<&str>,
    controller: Option<&str>,
    set: Option<&Bound<'py, PyDict>>,
    log_every: usize,
) -> PyResult<(String, Vec<String>, Bound<'py, PyAny>)> {
    if log_every == 0 {
        return Err(err("log_every must be at least 1"));
    }
    let s = load(py, scenario, plant, controller, set)?;
    let out = py.detach(|| s.run()).map_err(err)?;
    let cols = qsls::columns::columns_of(&out.samples);
    let names: Vec<String> = cols.iter().map(|c| c.0.clone()).collect();
    let rows: Vec<&qsls::runner::Sample> = out.samples.iter().step_by(log_every).collect();
    let mut flat = Vec::with_capacity(rows.len() * cols.len());
    for r in &rows {
        flat.extend(cols.iter().map(|(_, f)| f(r)));
    }
    let table = PyArray1::from_vec(py, flat).reshape([rows.len(), cols.len()])?;
    let summary = serde_json::to_string(&out.summary).map_err(err)?;
    Ok((summary, names, table.into_any()))
}

/// Many runs of one scenario (`qsls sweep`): the `sweep.json` it would write, as JSON text.
#[pyfunction]
#[pyo3(signature = (scenario, runs, vary=None, set=None, plant=None, controller=None, seed=1))]
#[allow(clippy::too_many_arguments)]
fn sweep(
    py: Python<'_>,
    scenario: &str,
    runs: usize,
    vary: Option<&Bound<'_, PyDict>>,
    set: Option<&Bound<'_, PyDict>>,
    plant: Option<&str>,
    controller: Option<&str>,
    seed: u64,
) -> PyResult<String> {
    let sets = sets_of(py, set)?;
    let mut varies = Vec::new();
    if let Some(v) = vary {
        for (k, range) in v.iter() {
            let (lo, hi): (f64, f64) = range.extract()?;
            let spec = format!("{}={lo}..{hi}", k.extract::<String>()?);
            varies.push(spec.parse::<qsls::sweep::Vary>().map_err(err)?);
        }
    }
    let overrides = overrides_of(plant, controller)?;
    let spec = qsls::sweep::SweepSpec {
        scenario,
        runs,
        varies: &varies,
        sets: &sets,
        overrides: &overrides,
        seed,
    };
    let s = py.detach(|| spec.sweep(&|| {})).map_err(err)?;
    serde_json::to_string(&s).map_err(err)
}

/// A measurement from its 21 numbers (see the module's doc).
fn measurement_of(a: &[f64]) -> PyResult<Measurement> {
    if a.len() != MEASUREMENT_LEN {
        return Err(err(format!(
            "a measurement is {MEASUREMENT_LEN} numbers (p_L, v_L, p_Q, v_Q, R row by row), got {}",
            a.len()
        )));
    }
    let v = |i: usize| Vector3::new(a[i], a[i + 1], a[i + 2]);
    Ok(Measurement {
        load_position: v(0),
        load_velocity: v(3),
        quad_position: v(6),
        quad_velocity: v(9),
        attitude: Matrix3::from_row_slice(&a[12..21]),
    })
}

fn measurement_array<'py>(py: Python<'py>, m: &Measurement) -> Bound<'py, PyArray1<f64>> {
    let mut out = [0.0; MEASUREMENT_LEN];
    for (i, v) in [
        &m.load_position,
        &m.load_velocity,
        &m.quad_position,
        &m.quad_velocity,
    ]
    .into_iter()
    .enumerate()
    {
        out[3 * i..3 * i + 3].copy_from_slice(v.as_slice());
    }
    for r in 0..3 {
        for c in 0..3 {
            out[12 + 3 * r + c] = m.attitude[(r, c)];
        }
    }
    // one numpy allocation (from_vec would wrap a Rust Vec in a capsule: dearer per call)
    PyArray1::from_slice(py, &out)
}

fn command_of(a: &[f64]) -> PyResult<Command> {
    if a.len() != COMMAND_LEN {
        return Err(err(format!(
            "a command is {COMMAND_LEN} numbers (T, omega_Q), got {}",
            a.len()
        )));
    }
    if !a.iter().all(|x| x.is_finite()) {
        return Err(err(format!("the command {a:?} is not finite")));
    }
    Ok(Command {
        thrust: a[0],
        body_rates: Vector3::new(a[1], a[2], a[3]),
    })
}

fn vector_of(name: &str, a: Option<PyReadonlyArray1<'_, f64>>) -> PyResult<Vector3<f64>> {
    let Some(a) = a else {
        return Ok(Vector3::zeros());
    };
    let s = a.as_slice()?;
    if s.len() != 3 || !s.iter().all(|x| x.is_finite()) {
        return Err(err(format!("{name} must be 3 finite numbers, got {s:?}")));
    }
    Ok(Vector3::new(s[0], s[1], s[2]))
}

/// The law's last diagnostics as a dict of floats and 3-vectors (lists).
fn diagnostics_dict<'py>(py: Python<'py>, d: &Diagnostics) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let v = |x: &Vector3<f64>| vec![x.x, x.y, x.z];
    out.set_item("e_p", v(&d.e_p))?;
    out.set_item("e_v", v(&d.e_v))?;
    out.set_item("n", v(&d.n))?;
    out.set_item("omega", v(&d.omega))?;
    out.set_item("n_d", v(&d.n_d))?;
    match &d.law {
        LawTerms::Ude(u) => {
            out.set_item("delta_l_hat", v(&u.delta_l_hat))?;
            out.set_item("delta_c_hat", v(&u.delta_c_hat))?;
            out.set_item("t_x", u.t_x)?;
            out.set_item("e_r", v(&u.e_r))?;
            out.set_item("ell", u.ell)?;
            out.set_item("ell_measured", u.ell_measured)?;
            out.set_item("m_l", u.m_l)?;
        }
        LawTerms::Geometric(g) => {
            out.set_item("load_force", v(&g.load_force))?;
            out.set_item("tension_demand", g.tension_demand)?;
            out.set_item("e_q", v(&g.e_q))?;
            out.set_item("e_rot", v(&g.e_rot))?;
        }
    }
    Ok(out)
}

struct ControllerState {
    law: Box<dyn controller::Controller>,
    last: Option<Diagnostics>,
}

/// A control law (any of `LawKind`) with its reference trajectory.
#[pyclass(module = "qsls._qsls")]
struct Controller {
    state: Mutex<ControllerState>,
    spec: LawSpec,
    trajectory: Box<dyn Trajectory>,
}

impl Controller {
    fn from_parts(spec: LawSpec, trajectory: Box<dyn Trajectory>) -> PyResult<Self> {
        spec.validate().map_err(err)?;
        Ok(Controller {
            state: Mutex::new(ControllerState {
                law: spec.build(),
                last: None,
            }),
            spec,
            trajectory,
        })
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, ControllerState> {
        // a panic cannot poison it: the law's errors are values
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }
}

#[pymethods]
impl Controller {
    /// `spec_json`: a `LawSpec` (a scenario's `controller` section) as JSON, `trajectory_json` a
    /// `TrajectorySpec` (a scenario's `trajectory`); `None` for the defaults (the UDE law; hover
    /// at `[0, 0, -1]`).
    #[new]
    #[pyo3(signature = (spec_json=None, trajectory_json=None))]
    fn new(spec_json: Option<&str>, trajectory_json: Option<&str>) -> PyResult<Self> {
        let spec: LawSpec = match spec_json {
            Some(t) => serde_json::from_str(t).map_err(|e| err(format!("controller spec: {e}")))?,
            None => LawSpec::default(),
        };
        let trajectory = match trajectory_json {
            Some(t) => {
                let spec: controller::TrajectorySpec =
                    serde_json::from_str(t).map_err(|e| err(format!("trajectory: {e}")))?;
                spec.validate().map_err(err)?;
                spec.build()
            }
            None => controller::TrajectorySpec::Hover {
                position: [0.0, 0.0, -1.0],
            }
            .build(),
        };
        Self::from_parts(spec, trajectory)
    }

    /// The law and trajectory a scenario flies (`law_spec()`: its control period, motor lag and
    /// velocity filter declared as `qsls run` declares them).
    #[staticmethod]
    #[pyo3(signature = (scenario, set=None, plant=None, controller=None))]
    fn from_scenario(
        py: Python<'_>,
        scenario: &Bound<'_, PyAny>,
        set: Option<&Bound<'_, PyDict>>,
        plant: Option<&str>,
        controller: Option<&str>,
    ) -> PyResult<Self> {
        let s = load(py, scenario, plant, controller, set)?;
        Self::from_parts(s.law_spec(), s.trajectory.build())
    }

    /// The command `[T, ω_Q]` at time `t` [s] for a 21-number measurement; the reference is the
    /// trajectory's at `t` unless `reference` (6 × 3: `p_d` and its derivatives 1-5) is given.
    #[pyo3(signature = (t, measurement, reference=None))]
    fn update<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        measurement: PyReadonlyArray1<'py, f64>,
        reference: Option<PyReadonlyArray2<'py, f64>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let m = measurement_of(measurement.as_slice()?)?;
        let point = match reference {
            None => self.trajectory.sample(t),
            Some(r) => {
                let a = r.as_array();
                if a.shape() != [DERIVS, 3] {
                    return Err(err(format!(
                        "reference must be {DERIVS} x 3 (p_d and its derivatives 1-5), got {:?}",
                        a.shape()
                    )));
                }
                let mut p = [Vector3::zeros(); DERIVS];
                for (k, pk) in p.iter_mut().enumerate() {
                    *pk = Vector3::new(a[[k, 0]], a[[k, 1]], a[[k, 2]]);
                }
                TrajectoryPoint { p }
            }
        };
        let mut st = self.lock();
        let out = st.law.update(t, &m, &point).map_err(err)?;
        st.last = Some(out.diagnostics);
        let c = out.command;
        Ok(PyArray1::from_slice(
            py,
            &[c.thrust, c.body_rates.x, c.body_rates.y, c.body_rates.z],
        ))
    }

    /// The last update's diagnostics (`None` before the first).
    #[getter]
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let last = self.lock().last;
        last.map(|d| diagnostics_dict(py, &d)).transpose()
    }

    /// The law's name (`ude`, `geometric`).
    #[getter]
    fn name(&self) -> &'static str {
        self.spec.kind.name()
    }

    /// The spec it was built from, as JSON.
    #[getter]
    fn spec_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.spec).map_err(err)
    }

    fn reset(&self) {
        let mut st = self.lock();
        st.law.reset();
        st.last = None;
    }

    fn save_state<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        PyBytes::new(py, &self.lock().law.save_state())
    }

    fn restore_state(&self, state: &[u8]) -> PyResult<()> {
        self.lock().law.restore_state(state).map_err(err)
    }
}

/// A plant (`analytic`, `rigid` or `mujoco`) at its true parameters.
#[pyclass(module = "qsls._qsls")]
struct Plant {
    plant: Mutex<AnyPlant>,
}

impl Plant {
    fn lock(&self) -> std::sync::MutexGuard<'_, AnyPlant> {
        self.plant.lock().unwrap_or_else(|p| p.into_inner())
    }
}

#[pymethods]
impl Plant {
    /// `params_json`: a scenario's `plant` section as JSON (its `kind` replaced by `kind`),
    /// `initial_json` its `initial` section; `dt` the physics step [s].
    #[new]
    #[pyo3(signature = (kind="analytic", params_json=None, initial_json=None, dt=1e-3))]
    fn new(
        kind: &str,
        params_json: Option<&str>,
        initial_json: Option<&str>,
        dt: f64,
    ) -> PyResult<Self> {
        let mut cfg: PlantConfig = match params_json {
            Some(t) => serde_json::from_str(t).map_err(|e| err(format!("plant: {e}")))?,
            None => PlantConfig::default(),
        };
        cfg.kind = PlantKind::from_name(kind).map_err(err)?;
        cfg.validate().map_err(err)?;
        let initial: InitialConfig = match initial_json {
            Some(t) => serde_json::from_str(t).map_err(|e| err(format!("initial: {e}")))?,
            None => InitialConfig::default(),
        };
        initial.validate().map_err(err)?;
        let plant = AnyPlant::build(&cfg, &initial, dt).map_err(err)?;
        Ok(Plant {
            plant: Mutex::new(plant),
        })
    }

    /// The plant a scenario flies, at its initial state.
    #[staticmethod]
    #[pyo3(signature = (scenario, set=None, plant=None))]
    fn from_scenario(
        py: Python<'_>,
        scenario: &Bound<'_, PyAny>,
        set: Option<&Bound<'_, PyDict>>,
        plant: Option<&str>,
    ) -> PyResult<Self> {
        let s = load(py, scenario, plant, None, set)?;
        let plant = AnyPlant::build(&s.plant, &s.initial, s.plant_dt_s).map_err(err)?;
        Ok(Plant {
            plant: Mutex::new(plant),
        })
    }

    /// One physics step holding `command` `[T, ω_Q]` and the external forces [N] on the load and
    /// on the quadrotor; returns the cable tension over the step [N].
    #[pyo3(signature = (command, load_force=None, quad_force=None))]
    fn step(
        &self,
        command: PyReadonlyArray1<'_, f64>,
        load_force: Option<PyReadonlyArray1<'_, f64>>,
        quad_force: Option<PyReadonlyArray1<'_, f64>>,
    ) -> PyResult<f64> {
        let c = command_of(command.as_slice()?)?;
        let forces = ExternalForces {
            load: vector_of("load_force", load_force)?,
            quad: vector_of("quad_force", quad_force)?,
        };
        Ok(self.lock().step(&c, &forces).tension)
    }

    /// The true state as a 21-number measurement.
    #[getter]
    fn measurement<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let m = self.lock().measurement();
        measurement_array(py, &m)
    }

    /// Simulation time [s].
    #[getter]
    fn time(&self) -> f64 {
        self.lock().time()
    }

    /// The physics step [s].
    #[getter]
    fn timestep(&self) -> f64 {
        self.lock().timestep()
    }

    #[getter]
    fn kind(&self) -> &'static str {
        self.lock().name()
    }

    fn save_state<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        PyBytes::new(py, &self.lock().save_state())
    }

    fn restore_state(&self, state: &[u8]) -> PyResult<()> {
        self.lock().restore_state(state).map_err(err)
    }
}

/// `num_envs` environments of one scenario for `qsls.gym` (the layout of an observation and
/// the meaning of an action: `src/env.rs` and `docs/python.md`).
#[pyclass(module = "qsls._qsls")]
struct Flights {
    inner: Mutex<env::Flights>,
}

impl Flights {
    fn lock(&self) -> std::sync::MutexGuard<'_, env::Flights> {
        self.inner.lock().unwrap_or_else(|p| p.into_inner())
    }
}

#[pymethods]
impl Flights {
    #[new]
    #[pyo3(signature = (scenario, num_envs=1, mode="residual", plant=None, controller=None,
        set=None, preview=3, preview_dt=0.1, thrust_scale=1.0, rate_scale=5.0,
        residual_thrust=0.2, residual_rate=1.0, action_penalty=0.01, initial_spread=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        scenario: &Bound<'_, PyAny>,
        num_envs: usize,
        mode: &str,
        plant: Option<&str>,
        controller: Option<&str>,
        set: Option<&Bound<'_, PyDict>>,
        preview: usize,
        preview_dt: f64,
        thrust_scale: f64,
        rate_scale: f64,
        residual_thrust: f64,
        residual_rate: f64,
        action_penalty: f64,
        initial_spread: f64,
    ) -> PyResult<Self> {
        let s = load(py, scenario, plant, controller, set)?;
        let options = env::EnvOptions {
            mode: env::ActionMode::from_name(mode).map_err(err)?,
            preview,
            preview_dt_s: preview_dt,
            thrust_scale,
            rate_scale,
            residual_thrust,
            residual_rate,
            action_penalty,
            initial_spread_m: initial_spread,
        };
        let flights = py
            .detach(|| env::Flights::new(s, options, num_envs))
            .map_err(err)?;
        Ok(Flights {
            inner: Mutex::new(flights),
        })
    }

    #[getter]
    fn num_envs(&self) -> usize {
        self.lock().num_envs()
    }

    #[getter]
    fn obs_len(&self) -> usize {
        self.lock().options().obs_len()
    }

    /// `(control period [s], episode duration [s])`.
    #[getter]
    fn timing(&self) -> (f64, f64) {
        let f = self.lock();
        (f.scenario().control_period_s, f.scenario().duration_s)
    }

    /// The scenario flown, every default written out, as JSON.
    #[getter]
    fn scenario_json(&self) -> PyResult<String> {
        serde_json::to_string(self.lock().scenario()).map_err(err)
    }

    /// Reset every environment (`seeds[i]`: reseed environment `i`, `None`: continue its
    /// sequence); the observations, `num_envs × obs_len`.
    fn reset<'py>(
        &self,
        py: Python<'py>,
        seeds: Vec<Option<u64>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut f = self.lock();
        if seeds.len() != f.num_envs() {
            return Err(err(format!(
                "reset needs one seed (or None) per environment: {} for {} environments",
                seeds.len(),
                f.num_envs()
            )));
        }
        let n = f.options().obs_len();
        let mut obs = vec![0.0; f.num_envs() * n];
        let flights: &mut env::Flights = &mut f;
        py.detach(|| flights.reset(&seeds, &mut obs)).map_err(err)?;
        PyArray1::from_vec(py, obs).reshape([seeds.len(), n])
    }

    /// One control period of every environment: `(obs, reward, terminated, truncated)`;
    /// `actions` is `num_envs × 4` in `[-1, 1]` (clipped), `autoreset` resets an environment
    /// that ended at the previous step instead of stepping it.
    #[allow(clippy::type_complexity)]
    #[pyo3(signature = (actions, autoreset=true))]
    fn step<'py>(
        &self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
        autoreset: bool,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
    )> {
        let mut f = self.lock();
        let num = f.num_envs();
        if actions.as_array().shape() != [num, env::ACTION_LEN] {
            return Err(err(format!(
                "actions must be {num} x {} (one row per environment), got {:?}",
                env::ACTION_LEN,
                actions.as_array().shape()
            )));
        }
        let a: Vec<f64> = actions.as_array().iter().copied().collect();
        let n = f.options().obs_len();
        let mut obs = vec![0.0; num * n];
        let mut out = vec![env::StepResult::default(); num];
        let flights: &mut env::Flights = &mut f;
        py.detach(|| flights.step(&a, autoreset, &mut obs, &mut out))
            .map_err(err)?;
        Ok((
            PyArray1::from_vec(py, obs).reshape([num, n])?,
            PyArray1::from_vec(py, out.iter().map(|r| r.reward).collect()),
            PyArray1::from_vec(py, out.iter().map(|r| r.terminated).collect()),
            PyArray1::from_vec(py, out.iter().map(|r| r.truncated).collect()),
        ))
    }

    /// `(time [s], true load error [m])` of each environment now.
    fn status(&self) -> Vec<(f64, f64)> {
        self.lock().status()
    }

    /// The law's command `[T, ω_Q]` at each environment's last observation (`residual` mode).
    fn law_commands<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let c = self.lock().law_commands();
        let flat = c
            .iter()
            .flat_map(|c| [c.thrust, c.body_rates.x, c.body_rates.y, c.body_rates.z])
            .collect();
        PyArray1::from_vec(py, flat).reshape([c.len(), env::ACTION_LEN])
    }
}

/// The MJCF the MuJoCo plant flies for a scenario: `(qsls.xml, scene.xml)` (the scene includes
/// the model as `qsls.xml`).
#[pyfunction]
fn mjcf(py: Python<'_>, scenario: &Bound<'_, PyAny>) -> PyResult<(String, String)> {
    let s = load(py, scenario, None, None, None)?;
    Ok((
        mujoco_plant::mjcf::model_xml(&s.plant.vehicle(), s.plant_dt_s),
        mujoco_plant::mjcf::scene_xml(),
    ))
}

/// The law kinds and the plant kinds, by name.
#[pyfunction]
fn laws() -> Vec<&'static str> {
    LawKind::ALL.iter().map(|k| k.name()).collect()
}

#[pyfunction]
fn plants() -> Vec<&'static str> {
    PlantKind::ALL.iter().map(|k| k.name()).collect()
}

#[pymodule]
fn _qsls(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("Error", m.py().get_type::<Error>())?;
    m.add("MEASUREMENT_LEN", MEASUREMENT_LEN)?;
    m.add("COMMAND_LEN", COMMAND_LEN)?;
    m.add_function(wrap_pyfunction!(scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_json, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(laws, m)?)?;
    m.add_function(wrap_pyfunction!(plants, m)?)?;
    m.add_function(wrap_pyfunction!(mjcf, m)?)?;
    m.add_class::<Controller>()?;
    m.add_class::<Plant>()?;
    m.add_class::<Flights>()?;
    Ok(())
}
