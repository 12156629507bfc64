//! Scenarios as data: a JSON file (or a built-in from `scenarios/`) describes a whole run;
//! `--set key=value` overrides any field by its dotted path.

use crate::disturbance::{DisturbanceConfig, Disturbances};
pub use crate::plant::config::{InitialConfig, PlantConfig, PlantKind};
use crate::plant::{AnyPlant, PlantError};
use crate::realism::{Profile, Realism, RealismState};
use crate::runner::{ClosedLoop, RunConfig, RunLabels, RunOutput};
use crate::sensing::{SensingConfig, Sensor};
use controller::fields::Bound;
use controller::{Choice, LawKind, LawSpec, TrajectorySpec};
use mujoco_plant::RigidState;
use serde::{Deserialize, Serialize};
use serde_json::Value;

include!(concat!(env!("OUT_DIR"), "/scenarios.rs"));

/// Why a scenario could not be loaded. Every message names what is wrong and where; the CLI
/// exits with code 2 for each.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// Neither a built-in name nor a file.
    #[error("no scenario named '{name}' and no such file (built-in: {builtin})")]
    NotFound { name: String, builtin: String },
    #[error("cannot read {path}: {source}")]
    Read {
        path: String,
        source: std::io::Error,
    },
    /// An error in the scenario `origin` (`built-in scenario 'hover'`, `file x.json`).
    #[error("{origin}: {source}")]
    In {
        origin: String,
        source: Box<ScenarioError>,
    },
    /// The JSON does not describe a scenario: at `path` (`controller.gains.k_x`).
    #[error("at '{path}': {message}")]
    Json { path: String, message: String },
    /// The same, once the `--set`s were applied.
    #[error("after --set, at '{path}': {message}")]
    JsonAfterSet { path: String, message: String },
    #[error("--set '{set}': expected key=value")]
    SetSyntax { set: String },
    /// A `--set` key that is no field: `reason` says where the path ends.
    #[error("unknown key '{key}': {reason}")]
    UnknownKey { key: String, reason: String },
    /// A value outside its admissible range or inconsistent with another; the message names
    /// the field and the range.
    #[error("{0}")]
    Invalid(String),
}

impl From<String> for ScenarioError {
    fn from(message: String) -> Self {
        ScenarioError::Invalid(message)
    }
}

/// The most plant steps one run may take (`duration_s / plant_dt_s`), so that no scenario runs on
/// without end: about ten minutes of the analytic plant's closed loop (5.6 µs a step,
/// docs/benchmarks.md).
pub const MAX_PLANT_STEPS: f64 = 1e8;

fn default_period() -> f64 {
    1e-3
}
fn default_bound() -> f64 {
    50.0
}

/// A whole run, as data.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Simulated time [s].
    pub duration_s: f64,
    /// Steady-state window `[from, to]` [s].
    pub window_s: [f64; 2],
    /// Controller period [s]. Default 1e-3.
    #[serde(default = "default_period")]
    pub control_period_s: f64,
    /// Plant step [s]. Default 1e-3.
    #[serde(default = "default_period")]
    pub plant_dt_s: f64,
    /// Stop as diverged above this load error [m]. Default 50.
    #[serde(default = "default_bound")]
    pub divergence_bound_m: f64,
    #[serde(default)]
    pub plant: PlantConfig,
    #[serde(default)]
    pub controller: LawSpec,
    pub trajectory: TrajectorySpec,
    #[serde(default)]
    pub initial: InitialConfig,
    #[serde(default)]
    pub disturbance: DisturbanceConfig,
    /// The measurement model (motion capture in the experiments).
    #[serde(default)]
    pub sensing: SensingConfig,
    /// What the paper reports for this scenario, for the validation report.
    #[serde(default)]
    pub paper: Option<PaperResult>,
    /// The scenario's own pass criteria for `qsls validate` (strikes, wind, estimates).
    #[serde(default)]
    pub criteria: Criteria,
    /// The lab's imperfections of sensing and actuation (`"ideal"`, the default, `"lab"`, or
    /// the fields; docs/realism.md).
    #[serde(default, deserialize_with = "crate::realism::deserialize")]
    pub realism: Realism,
}

/// The criteria `qsls validate` holds a scenario to besides the paper's figure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Criteria {
    /// After a strike, the cable angle must be back under `strike_angle_deg` within this [s].
    /// Default 3 (Sec. VII-B1: "within 3 s").
    pub strike_settle_s: f64,
    /// [deg]. Default 2.
    pub strike_angle_deg: f64,
    /// After a wind change, the load error must be under `wind_error_m` after this [s]. Default 5.
    pub wind_settle_s: f64,
    /// [m]. Default 0.02.
    pub wind_error_m: f64,
    /// The estimates are averaged over the last this-many seconds of a phase [s]. Default 10.
    pub estimate_window_s: f64,
    /// Largest relative error of the mean `Δ̂_L` against the external-force part. Default 0.1.
    pub estimate_tolerance: f64,
    /// The calm before a phase that the estimate is taken relative to [s]. Default 5.
    pub calm_s: f64,
}

impl Default for Criteria {
    fn default() -> Self {
        Criteria {
            strike_settle_s: 3.0,
            strike_angle_deg: 2.0,
            wind_settle_s: 5.0,
            wind_error_m: 0.02,
            estimate_window_s: 10.0,
            estimate_tolerance: 0.10,
            calm_s: 5.0,
        }
    }
}

impl Criteria {
    pub fn validate(&self) -> Result<(), String> {
        let c = self;
        for (name, v) in [
            ("strike_settle_s", c.strike_settle_s),
            ("strike_angle_deg", c.strike_angle_deg),
            ("wind_settle_s", c.wind_settle_s),
            ("wind_error_m", c.wind_error_m),
            ("estimate_window_s", c.estimate_window_s),
            ("estimate_tolerance", c.estimate_tolerance),
            ("calm_s", c.calm_s),
        ] {
            Bound::positive(f64::INFINITY).check(&format!("criteria.{name}"), "", v)?;
        }
        Ok(())
    }
}

/// Typed overrides from the command line: `--plant`, `--controller`, applied after the file
/// and its `--set`s; `--realism`, applied before the `--set`s (so that they can change one of
/// the profile's values).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Overrides {
    pub plant: Option<PlantKind>,
    pub controller: Option<LawKind>,
    pub realism: Option<Profile>,
}

impl Overrides {
    pub fn apply(&self, s: &mut Scenario) {
        if let Some(p) = self.plant {
            s.plant.kind = p;
        }
        if let Some(c) = self.controller {
            s.controller.kind = c;
        }
    }
}

/// A number the paper reports, and which summary metric it compares with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperResult {
    /// The figure or section.
    pub source: String,
    /// A `summary.json` field, e.g. `mean_load_error_m`.
    pub metric: String,
    pub value: f64,
    /// The same figure the paper gives for the laws it compares with (its [29], [16]).
    #[serde(default)]
    pub others: Vec<PaperFigure>,
}

/// A figure the paper gives for another law, by its reference.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperFigure {
    /// The law's reference in the paper, e.g. `[29]`.
    pub source: String,
    pub value: f64,
}

/// The names of the built-in scenarios.
pub fn builtin_names() -> Vec<&'static str> {
    BUILTIN.iter().map(|(n, _)| *n).collect()
}

/// A scenario from a built-in name or a file path, with `key=value` overrides applied.
pub fn load(name_or_path: &str, sets: &[String]) -> Result<Scenario, ScenarioError> {
    let (text, origin) = if let Some((_, text)) = BUILTIN.iter().find(|(n, _)| *n == name_or_path) {
        (
            text.to_string(),
            format!("built-in scenario '{name_or_path}'"),
        )
    } else if std::path::Path::new(name_or_path).is_file() {
        let text = std::fs::read_to_string(name_or_path).map_err(|source| ScenarioError::Read {
            path: name_or_path.to_string(),
            source,
        })?;
        (text, format!("file {name_or_path}"))
    } else {
        return Err(ScenarioError::NotFound {
            name: name_or_path.to_string(),
            builtin: builtin_names().join(", "),
        });
    };
    parse(&text, sets).map_err(|e| ScenarioError::In {
        origin,
        source: Box::new(e),
    })
}

/// [`load`], then the typed `overrides`.
pub fn load_with(
    name_or_path: &str,
    sets: &[String],
    overrides: &Overrides,
) -> Result<Scenario, ScenarioError> {
    let mut all = Vec::with_capacity(sets.len() + 1);
    if let Some(p) = overrides.realism {
        all.push(format!("realism=\"{}\"", p.name()));
    }
    all.extend(sets.iter().cloned());
    let mut s = load(name_or_path, &all)?;
    overrides.apply(&mut s);
    Ok(s)
}

/// Parse scenario JSON and apply overrides.
pub fn parse(text: &str, sets: &[String]) -> Result<Scenario, ScenarioError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let base: Scenario = serde_path_to_error::deserialize(de).map_err(|e| ScenarioError::Json {
        path: e.path().to_string(),
        message: e.inner().to_string(),
    })?;
    if sets.is_empty() {
        base.validate()?;
        return Ok(base);
    }
    // Overrides act on the scenario with every default written out, so every field has a path.
    let mut value =
        serde_json::to_value(&base).map_err(|e| ScenarioError::Invalid(e.to_string()))?;
    for set in sets {
        apply_set(&mut value, set)?;
        // a realism profile's name becomes its fields, so that a later set can change one
        if let Some(name) = value.get("realism").and_then(Value::as_str) {
            let fields = Realism::profile(name)
                .and_then(|r| serde_json::to_value(r).map_err(|e| e.to_string()))
                .map_err(ScenarioError::Invalid)?;
            value["realism"] = fields;
        }
    }
    let s: Scenario =
        serde_path_to_error::deserialize(value).map_err(|e| ScenarioError::JsonAfterSet {
            path: e.path().to_string(),
            message: e.inner().to_string(),
        })?;
    s.validate()?;
    Ok(s)
}

/// Apply one `dotted.key=value` (value parsed as JSON, else taken as a string).
pub fn apply_set(root: &mut Value, set: &str) -> Result<(), ScenarioError> {
    let (key, raw) = set
        .split_once('=')
        .ok_or_else(|| ScenarioError::SetSyntax {
            set: set.to_string(),
        })?;
    let key = key.trim();
    let new: Value =
        serde_json::from_str(raw.trim()).unwrap_or_else(|_| Value::String(raw.trim().to_string()));
    let mut node = root;
    let parts: Vec<&str> = key.split('.').collect();
    for (i, part) in parts.iter().enumerate() {
        let here = parts[..i].join(".");
        node = match node {
            Value::Object(map) => {
                let known: Vec<String> = map.keys().cloned().collect();
                map.get_mut(*part)
                    .ok_or_else(|| ScenarioError::UnknownKey {
                        key: key.to_string(),
                        reason: format!(
                            "'{}' has no field '{part}' (fields: {})",
                            if here.is_empty() { "scenario" } else { &here },
                            known.join(", ")
                        ),
                    })?
            }
            Value::Array(items) => {
                let len = items.len();
                part.parse::<usize>()
                    .ok()
                    .and_then(|idx| items.get_mut(idx))
                    .ok_or_else(|| ScenarioError::UnknownKey {
                        key: key.to_string(),
                        reason: format!(
                            "'{here}' is a list of {len}; '{part}' is not an index into it"
                        ),
                    })?
            }
            _ => {
                return Err(ScenarioError::UnknownKey {
                    key: key.to_string(),
                    reason: format!("'{here}' is a value, not a group"),
                });
            }
        };
    }
    *node = new;
    Ok(())
}

impl Scenario {
    /// Checks the values serde cannot: each error names the field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.check().map_err(ScenarioError::Invalid)
    }

    fn check(&self) -> Result<(), String> {
        for (name, v) in [
            ("duration_s", self.duration_s),
            ("control_period_s", self.control_period_s),
            ("plant_dt_s", self.plant_dt_s),
            ("divergence_bound_m", self.divergence_bound_m),
        ] {
            Bound::positive(f64::INFINITY).check(name, "", v)?;
        }
        mujoco_plant::VehicleParams::check_timestep(self.plant_dt_s)
            .map_err(|e| format!("plant_dt_s: {e}"))?;
        let ratio = self.control_period_s / self.plant_dt_s;
        if (ratio - ratio.round()).abs() > 1e-9 || ratio.round() < 1.0 {
            return Err(format!(
                "control_period_s ({}) must be a whole multiple of plant_dt_s ({})",
                self.control_period_s, self.plant_dt_s
            ));
        }
        let steps = self.duration_s / self.plant_dt_s;
        if steps > MAX_PLANT_STEPS {
            return Err(format!(
                "duration_s / plant_dt_s = {steps:e} plant steps; at most {MAX_PLANT_STEPS:e} are flown \
                 in one run (lengthen plant_dt_s or shorten duration_s)"
            ));
        }
        let [a, b] = self.window_s;
        if !(a.is_finite() && b.is_finite() && 0.0 <= a && a < b && b <= self.duration_s + 1e-9) {
            return Err(format!(
                "window_s must satisfy 0 <= from < to <= duration_s, got {:?}",
                self.window_s
            ));
        }
        self.plant.validate()?;
        self.controller
            .validate()
            .map_err(|e| format!("controller.{e}"))?;
        self.disturbance.validate()?;
        self.sensing.validate()?;
        self.trajectory.validate()?;
        self.criteria.validate()?;
        self.initial.validate()?;
        self.realism.validate()?;
        Ok(())
    }

    pub fn run_config(&self) -> RunConfig {
        RunConfig {
            duration_s: self.duration_s,
            window_s: self.window_s,
            control_period_s: self.control_period_s,
            plant_dt_s: self.plant_dt_s,
            divergence_bound_m: self.divergence_bound_m,
        }
    }

    /// The initial state of a rigid plant: the paper's initial condition, rotors at hover thrust.
    pub fn rigid_initial_state(&self) -> RigidState {
        self.plant.rigid_initial_state(&self.initial)
    }

    /// The controller's spec with what it is declared to fly with filled in where the scenario
    /// leaves it open (`null`): the control period is the scenario's, the actuator lag its rigid
    /// plant's motor time constant (0 on the analytic plant, which has no motors), the rate loop
    /// its rigid plant's gains (none on the analytic plant, which flies the body rates as
    /// commanded), the velocity filter its motion-capture loop's (none without motion capture).
    pub fn law_spec(&self) -> LawSpec {
        let mut spec = self.controller.clone();
        let o = &mut spec.options;
        o.control_period_s.get_or_insert(self.control_period_s);
        o.actuator_lag_s.get_or_insert(match self.plant.kind {
            PlantKind::Analytic => 0.0,
            PlantKind::Mujoco | PlantKind::Rigid => self.plant.airframe.motor_time_constant,
        });
        o.rate_loop_gains.get_or_insert(match self.plant.kind {
            PlantKind::Analytic => [0.0; 3],
            PlantKind::Mujoco | PlantKind::Rigid => self.plant.rate_loop.gains,
        });
        o.velocity_cutoff_hz
            .get_or_insert(if self.sensing.motion_capture {
                self.sensing.velocity_cutoff_hz
            } else {
                0.0
            });
        spec
    }

    /// The closed loop of this scenario, at its initial state (an error if the plant cannot be
    /// built).
    pub fn closed_loop(&self) -> Result<ClosedLoop, PlantError> {
        // the realism's rotors and mocap noise in the plant and the sensor (the law is declared
        // the scenario's own: law_spec reads the unchanged airframe)
        let mut plant = self.plant.clone();
        if let Some(tau) = self.realism.motor_time_constant_s {
            plant.airframe.motor_time_constant = tau;
        }
        let mut sensing = self.sensing.clone();
        if let Some(noise) = self.realism.mocap_position_noise_m {
            sensing.position_noise_m = noise;
        }
        Ok(ClosedLoop {
            plant: AnyPlant::build(&plant, &self.initial, self.plant_dt_s)?,
            controller: self.law_spec().build(),
            trajectory: self.trajectory.build(),
            disturbances: Disturbances::new(&self.disturbance),
            sensor: Sensor::new(&sensing),
            realism: RealismState::new(&self.realism),
            true_model: self.plant.model,
            believed_ell: self.controller.model.ell,
            config: self.run_config(),
            labels: RunLabels {
                scenario: self.name.clone(),
                plant: self.plant.kind.name().into(),
                controller: self.controller.kind.name().to_string(),
            },
        })
    }

    /// Run the scenario in memory (an error if the plant cannot be built).
    pub fn run(&self) -> Result<RunOutput, PlantError> {
        Ok(self.closed_loop()?.run())
    }
}
