//! What an FMU's model must provide to the shared plumbing ([`FmuModel`]), and the checks every
//! model's variables get the same way.

use crate::description::{Described, ModelInfo};
use crate::variables::{Causality, Kind, Variability, Variables};

/// Whether the experiment is initialised (fixed parameters frozen).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Configuring,
    Running,
}

/// Why a step stopped early.
#[derive(Clone, Debug, PartialEq)]
pub struct StepFailure {
    /// The time up to which the step succeeded [s].
    pub reached: f64,
    pub message: String,
}

/// One FMU's model: its variables' values and whatever it computes from them. The plumbing
/// (`abi`, `instance`, `snapshot`) does the FMI side: pointers, the state machine, logging,
/// range checks, state copies.
pub trait FmuModel: Clone + Sized + 'static {
    /// What a variable of this model may be bound to (see [`crate::variables::Variable::bind`]).
    type Bind: Copy + 'static;
    /// The model's identity and description (for `modelDescription.xml`).
    fn info() -> &'static ModelInfo;
    /// The variable table (built once per load of the library).
    fn variables() -> &'static Variables<Self::Bind>;
    /// The description and its GUID, computed once per process from [`FmuModel::info`] and
    /// [`FmuModel::variables`] (an [`crate::unload::UntilUnload`] cell of [`Described::new`]: the
    /// one static each model keeps, freed when the host unloads the library).
    fn described() -> &'static Described;
    /// The GUID (see [`crate::description::guid_of`]).
    fn guid() -> &'static str {
        &Self::described().guid
    }
    /// The FMI 3.0 description and its instantiation token (an `UntilUnload` cell of
    /// [`Described::new3`]).
    fn described3() -> &'static Described;
    /// The FMI 3.0 instantiation token.
    fn token3() -> &'static str {
        &Self::described3().guid
    }
    /// The FMI 3.0 `modelDescription.xml`.
    fn model_description3() -> &'static str {
        &Self::described3().xml
    }
    /// `modelDescription.xml`.
    fn model_description() -> &'static str {
        &Self::described().xml
    }
    /// `documentation/index.html`.
    fn documentation_html() -> String {
        crate::description::documentation_html(Self::info(), Self::variables())
    }
    /// Every variable at its start value: the just-instantiated model.
    fn new() -> Self;
    /// Value of each variable, by value reference (Integers stored exactly as f64).
    fn values(&self) -> &[f64];
    /// Write values already checked with [`check_set`]; on error nothing is changed.
    fn apply_set(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String>;
    /// `fmi2SetupExperiment(startTime)`.
    fn set_start_time(&mut self, t0: f64);
    /// The start time set so far [s].
    fn start_time(&self) -> f64;
    /// The current communication point [s].
    fn time(&self) -> f64;
    /// `fmi2ExitInitializationMode`: freeze the fixed parameters, compute the initial outputs.
    fn initialize(&mut self) -> Result<(), String>;
    /// The grid the model steps on inside a `fmi2DoStep`: the parameter's name and its value [s]
    /// (`plant.dt`, `control.period`). A communication step that needs more than
    /// [`MAX_GRID_STEPS`] of it is refused before it starts.
    fn grid(&self) -> (&'static str, f64);
    /// `fmi2DoStep(t, h)` from the model's own time `t`.
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), StepFailure>;
    /// The model's state beyond the variables' values, as bytes of its own format.
    fn save_extra(&self) -> Vec<u8>;
    /// The model with these `values` and the `extra` bytes [`FmuModel::save_extra`] wrote,
    /// initialised or not; an error says what is wrong with them.
    fn restore(values: Vec<f64>, extra: &[u8], initialized: bool) -> Result<Self, String>;
}

/// The most grid steps one `fmi2DoStep` takes ([`FmuModel::grid`]): a master that asks for more
/// gets `fmi2Error` at once instead of a call that does not return for minutes.
pub const MAX_GRID_STEPS: f64 = 1e6;

/// Why a variable may not be read or written as asked. The messages are the log lines the
/// FMUs write.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum VariableError {
    #[error("unknown value reference {vr} (the model has 0..{last})")]
    UnknownReference { vr: u32, last: usize },
    /// Accessed through the wrong `fmi2Get*`/`fmi2Set*` (enumerations are Integers).
    #[error("value reference {vr} ({name}) is {is:?}, not {asked:?}")]
    WrongKind {
        vr: u32,
        name: String,
        is: Kind,
        asked: Kind,
    },
    #[error("{name} is an output and cannot be set")]
    Output { name: String },
    #[error("{name} is a fixed parameter: set it before fmi2ExitInitializationMode")]
    Fixed { name: String },
    #[error("{name} must be a whole number, got {value}")]
    NotWhole { name: String, value: f64 },
    /// Not finite, outside the declared range, or not a value of the enumeration: the message
    /// names the variable and the range.
    #[error("{0}")]
    Value(String),
}

/// Check that `vr` exists and is accessed as `kind` (enumerations as Integer).
pub fn check_vr<B>(vars: &Variables<B>, vr: u32, kind: Kind) -> Result<usize, VariableError> {
    let i = vr as usize;
    match vars.list.get(i) {
        None => Err(VariableError::UnknownReference {
            vr,
            last: vars.list.len() - 1,
        }),
        Some(v) if v.kind != kind => Err(VariableError::WrongKind {
            vr,
            name: v.name.clone(),
            is: v.kind,
            asked: kind,
        }),
        Some(_) => Ok(i),
    }
}

/// Check that `value` may be written to `vr` now; nothing is written.
pub fn check_set<B>(
    vars: &Variables<B>,
    vr: u32,
    kind: Kind,
    value: f64,
    phase: Phase,
) -> Result<usize, VariableError> {
    let i = check_vr(vars, vr, kind)?;
    let v = &vars.list[i];
    match (v.causality, v.variability, phase) {
        (Causality::Output, _, _) => {
            return Err(VariableError::Output {
                name: v.name.clone(),
            });
        }
        (Causality::Parameter, Variability::Fixed, Phase::Running) => {
            return Err(VariableError::Fixed {
                name: v.name.clone(),
            });
        }
        _ => {}
    }
    if kind == Kind::Integer && value.fract() != 0.0 {
        return Err(VariableError::NotWhole {
            name: v.name.clone(),
            value,
        });
    }
    v.check(value, &vars.types).map_err(VariableError::Value)?;
    Ok(i)
}
