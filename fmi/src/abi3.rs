//! The FMI 3.0 Co-Simulation C ABI: every function FMI 3.0 defines, generic over the model,
//! on the same instance, state machine, checks and state format as FMI 2 (`abi.rs`). Each one
//! converts pointers, checks them, checks the call against the state machine and runs the safe
//! code in `instance.rs` inside `catch_unwind`; nothing unwinds into the host.
//!
//! What differs from FMI 2: `fmi3InstantiateCoSimulation` and its log callback; the start time
//! comes with `fmi3EnterInitializationMode`; Float64 for Real, Int32 for Integer, Int64 for the
//! Enumerations; the independent variable `time` after the table's variables; `fmi3DoStep`
//! reports `eventHandlingNeeded`, `terminateSimulation`, `earlyReturn` and the last successful
//! time itself. Model Exchange, Scheduled Execution, event mode, clocks and the other types'
//! accessors return `fmi3Error` with a log line (or NULL, for the instantiation functions).
//!
//! An FMU crate exports them for its model with [`crate::export_fmi3!`]: one cdylib, one model.
#![allow(non_snake_case, non_camel_case_types, clippy::missing_safety_doc)]

use crate::abi::{
    ANY, GETTABLE, SETTABLE, deserialize_state, free_fmu_state, get_fmu_state, guarded,
    serialize_state, serialized_size, set_fmu_state, slice, slice_mut, string,
};
use crate::instance::{Instance, LogSink, Logger3, Standard, State, Status, emit, resource_path};
use crate::model::{FmuModel, check_vr};
use crate::variables::Kind;
use std::ffi::{CString, c_char, c_double, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Boolean = bool;
pub type fmi3String = *const c_char;
pub type fmi3Status = c_int;
pub type fmi3Float64 = c_double;

use State::*;

/// `fmi3Instantiate*` failed: say why through the host's callback (or stderr) and return NULL.
fn refuse(sink: &LogSink, name: &str, msg: &str) -> fmi3Instance {
    emit(
        sink,
        &CString::new(name.replace('\0', " ")).unwrap_or_default(),
        Status::Error,
        "logStatusError",
        msg,
    );
    std::ptr::null_mut()
}

pub fn fmi3GetVersion<M: FmuModel>() -> *const c_char {
    c"3.0".as_ptr()
}

pub unsafe fn fmi3InstantiateCoSimulation<M: FmuModel>(
    instance_name: fmi3String,
    token: fmi3String,
    resource_path_: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate: *const fmi3ValueReference,
    _n_required_intermediate: usize,
    env: fmi3InstanceEnvironment,
    log_message: Option<Logger3>,
    _intermediate_update: *mut c_void,
) -> fmi3Instance {
    let made = catch_unwind(AssertUnwindSafe(|| {
        let sink = LogSink::fmi3(log_message, env);
        // SAFETY: NUL-terminated strings from the host (or NULL, handled).
        let Some(name) = (unsafe { string(instance_name) }) else {
            return refuse(
                &sink,
                "?",
                "fmi3InstantiateCoSimulation: instanceName is NULL",
            );
        };
        let ours = M::token3();
        match unsafe { string(token) } {
            Some(t) if t == ours => {}
            Some(t) => {
                return refuse(
                    &sink,
                    &name,
                    &format!(
                        "fmi3InstantiateCoSimulation: instantiationToken {t} does not match this FMU's {ours}"
                    ),
                );
            }
            None => {
                return refuse(
                    &sink,
                    &name,
                    "fmi3InstantiateCoSimulation: instantiationToken is NULL",
                );
            }
        }
        if event_mode_used {
            return refuse(
                &sink,
                &name,
                "fmi3InstantiateCoSimulation: eventModeUsed = true, but this FMU has no event mode (hasEventMode = false)",
            );
        }
        let mut inst = Box::new(Instance::<M>::new(&name, sink, logging_on));
        let location = unsafe { string(resource_path_) }.unwrap_or_default();
        inst.resources = if location.is_empty() {
            None
        } else if location.starts_with("file:") {
            resource_path(&location)
        } else {
            Some(std::path::PathBuf::from(&location))
        };
        inst.log(Status::Ok, "logEvents", "instantiated");
        Box::into_raw(inst) as fmi3Instance
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateModelExchange` / `fmi3InstantiateScheduledExecution`: not this FMU's
/// interfaces.
fn instantiate_other(
    func: &str,
    name: fmi3String,
    env: fmi3InstanceEnvironment,
    log_message: Option<Logger3>,
) -> fmi3Instance {
    catch_unwind(AssertUnwindSafe(|| {
        let sink = LogSink::fmi3(log_message, env);
        let name = unsafe { string(name) }.unwrap_or_else(|| "?".into());
        refuse(
            &sink,
            &name,
            &format!("{func}: this FMU supports Co-Simulation only (fmi3InstantiateCoSimulation)"),
        )
    }))
    .unwrap_or(std::ptr::null_mut())
}

pub unsafe fn fmi3InstantiateModelExchange<M: FmuModel>(
    instance_name: fmi3String,
    _token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    _logging_on: fmi3Boolean,
    env: fmi3InstanceEnvironment,
    log_message: Option<Logger3>,
) -> fmi3Instance {
    instantiate_other(
        "fmi3InstantiateModelExchange",
        instance_name,
        env,
        log_message,
    )
}

#[allow(clippy::too_many_arguments)]
pub unsafe fn fmi3InstantiateScheduledExecution<M: FmuModel>(
    instance_name: fmi3String,
    _token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    _logging_on: fmi3Boolean,
    env: fmi3InstanceEnvironment,
    log_message: Option<Logger3>,
    _clock_update: *mut c_void,
    _lock_preemption: *mut c_void,
    _unlock_preemption: *mut c_void,
) -> fmi3Instance {
    instantiate_other(
        "fmi3InstantiateScheduledExecution",
        instance_name,
        env,
        log_message,
    )
}

pub unsafe fn fmi3FreeInstance<M: FmuModel>(c: fmi3Instance) {
    // the same instance type and magic as FMI 2: one way to free
    unsafe { crate::abi::fmi2FreeInstance::<M>(c) }
}

pub unsafe fn fmi3SetDebugLogging<M: FmuModel>(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    guarded::<M>(c, "fmi3SetDebugLogging", ANY, |inst| {
        let Some(cats) = (unsafe { slice(categories, n) }) else {
            return inst.error("fmi3SetDebugLogging: categories is NULL");
        };
        let mut names = Vec::with_capacity(n);
        for &p in cats {
            match unsafe { string(p) } {
                Some(s) => names.push(s),
                None => return inst.error("fmi3SetDebugLogging: a category is NULL"),
            }
        }
        inst.set_debug_logging(logging_on, &names)
    })
}

pub fn fmi3EnterInitializationMode<M: FmuModel>(
    c: fmi3Instance,
    _tol_defined: fmi3Boolean,
    _tol: fmi3Float64,
    start: fmi3Float64,
    _stop_defined: fmi3Boolean,
    _stop: fmi3Float64,
) -> fmi3Status {
    guarded::<M>(c, "fmi3EnterInitializationMode", &[Instantiated], |inst| {
        let s = inst.setup_experiment(start);
        if s == Status::Ok {
            inst.state = InitializationMode;
        }
        s
    })
}

pub fn fmi3ExitInitializationMode<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    guarded::<M>(
        c,
        "fmi3ExitInitializationMode",
        &[InitializationMode],
        |inst| inst.exit_initialization_mode(),
    )
}

pub fn fmi3Terminate<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    guarded::<M>(c, "fmi3Terminate", &[StepComplete, StepFailed], |inst| {
        inst.state = Terminated;
        inst.log(Status::Ok, "logEvents", "terminated");
        Status::Ok
    })
}

pub fn fmi3Reset<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    guarded::<M>(c, "fmi3Reset", ANY, |inst| inst.reset())
}

/// The FMI 3 type a variable of the table is read and written as.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Type3 {
    Float64,
    Int32,
    /// The Enumerations.
    Int64,
}

impl Type3 {
    fn kind(self) -> Kind {
        match self {
            Type3::Float64 => Kind::Real,
            Type3::Int32 | Type3::Int64 => Kind::Integer,
        }
    }
}

/// The table elements `vr` names for access as `t`: the first one and how many (an array's
/// value reference is its first element's; `time` is after the table). The FMI 2 checks, and
/// Enumerations only as Int64.
fn elements3<M: FmuModel>(vr: u32, t: Type3) -> Result<(usize, usize), String> {
    let vars = M::variables();
    let n = vars.list.len();
    if vr as usize == n && t == Type3::Float64 {
        return Ok((n, 1)); // `time`
    }
    let i = check_vr(vars, vr, t.kind()).map_err(|e| e.to_string())?;
    let Some((first, len)) = M::described3().by_vr3[i] else {
        return Err(format!(
            "unknown value reference {vr} ({} is an element of an array, whose value reference is its first element's)",
            vars.list[i].name
        ));
    };
    let v = &vars.list[first];
    match (t, v.enumeration.is_some()) {
        (Type3::Int32, true) => Err(format!(
            "value reference {vr} ({}) is an Enumeration: read and write it with fmi3GetInt64 / fmi3SetInt64",
            v.name
        )),
        (Type3::Int64, false) => Err(format!(
            "value reference {vr} ({}) is not an Enumeration, not Int64",
            v.name
        )),
        _ => Ok((first, len)),
    }
}

/// The elements the value references name, in order, or why not; an error unless they have
/// `n_values` values between them.
fn expand3<M: FmuModel>(
    func: &str,
    vrs: &[u32],
    t: Type3,
    n_values: usize,
) -> Result<Vec<(usize, usize)>, String> {
    let spans = vrs
        .iter()
        .map(|&v| elements3::<M>(v, t))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| format!("{func}: {e}"))?;
    let total: usize = spans.iter().map(|s| s.1).sum();
    if total != n_values {
        return Err(format!(
            "{func}: nValues = {n_values}, but the {} variables asked have {total} values",
            vrs.len()
        ));
    }
    Ok(spans)
}

#[allow(clippy::too_many_arguments)]
fn get3<M: FmuModel, T>(
    c: fmi3Instance,
    func: &str,
    t: Type3,
    vr: *const fmi3ValueReference,
    nvr: usize,
    out: *mut T,
    n_values: usize,
    conv: fn(f64) -> T,
) -> fmi3Status {
    guarded::<M>(c, func, GETTABLE, |inst| {
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, nvr) }, unsafe {
            slice_mut(out, n_values)
        }) else {
            return inst.error(&format!(
                "{func}: valueReferences or values is NULL with nValueReferences = {nvr}"
            ));
        };
        let spans = match expand3::<M>(func, vrs, t, n_values) {
            Ok(s) => s,
            Err(e) => return inst.error(&e),
        };
        let n = M::variables().list.len();
        let mut k = 0;
        for (first, len) in spans {
            for i in first..first + len {
                out[k] = conv(if i == n {
                    inst.model.time()
                } else {
                    inst.model.values()[i]
                });
                k += 1;
            }
        }
        Status::Ok
    })
}

#[allow(clippy::too_many_arguments)]
fn set3<M: FmuModel, T: Copy>(
    c: fmi3Instance,
    func: &str,
    t: Type3,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    conv: fn(T) -> f64,
) -> fmi3Status {
    guarded::<M>(c, func, SETTABLE, |inst| {
        let (Some(vrs), Some(vals)) = (unsafe { slice(vr, nvr) }, unsafe {
            slice(values, n_values)
        }) else {
            return inst.error(&format!(
                "{func}: valueReferences or values is NULL with nValueReferences = {nvr}"
            ));
        };
        let spans = match expand3::<M>(func, vrs, t, n_values) {
            Ok(s) => s,
            Err(e) => return inst.error(&format!("{e}; nothing was set")),
        };
        let n = M::variables().list.len();
        if spans.iter().any(|s| s.0 == n) {
            return inst.error(&format!(
                "{func}: time is the independent variable and cannot be set; nothing was set"
            ));
        }
        let elements: Vec<u32> = spans
            .iter()
            .flat_map(|&(first, len)| (first..first + len).map(|i| i as u32))
            .collect();
        let values: Vec<f64> = vals.iter().map(|&x| conv(x)).collect();
        inst.set(func, t.kind(), &elements, &values)
    })
}

pub fn fmi3GetFloat64<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut c_double,
    n_values: usize,
) -> fmi3Status {
    get3::<M, _>(
        c,
        "fmi3GetFloat64",
        Type3::Float64,
        vr,
        nvr,
        values,
        n_values,
        |v| v,
    )
}

pub fn fmi3GetInt32<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut i32,
    n_values: usize,
) -> fmi3Status {
    get3::<M, _>(
        c,
        "fmi3GetInt32",
        Type3::Int32,
        vr,
        nvr,
        values,
        n_values,
        |v| v as i32,
    )
}

pub fn fmi3GetInt64<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut i64,
    n_values: usize,
) -> fmi3Status {
    get3::<M, _>(
        c,
        "fmi3GetInt64",
        Type3::Int64,
        vr,
        nvr,
        values,
        n_values,
        |v| v as i64,
    )
}

pub fn fmi3SetFloat64<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const c_double,
    n_values: usize,
) -> fmi3Status {
    set3::<M, _>(
        c,
        "fmi3SetFloat64",
        Type3::Float64,
        vr,
        nvr,
        values,
        n_values,
        |v| v,
    )
}

pub fn fmi3SetInt32<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const i32,
    n_values: usize,
) -> fmi3Status {
    set3::<M, _>(
        c,
        "fmi3SetInt32",
        Type3::Int32,
        vr,
        nvr,
        values,
        n_values,
        |v| v as f64,
    )
}

pub fn fmi3SetInt64<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const i64,
    n_values: usize,
) -> fmi3Status {
    set3::<M, _>(
        c,
        "fmi3SetInt64",
        Type3::Int64,
        vr,
        nvr,
        values,
        n_values,
        |v| v as f64,
    )
}

/// An accessor of a type this model has no variables of: any value reference is unknown.
pub fn no_such_type3<M: FmuModel>(
    c: fmi3Instance,
    func: &str,
    states: &[State],
    vr: *const fmi3ValueReference,
    nvr: usize,
) -> fmi3Status {
    guarded::<M>(c, func, states, |inst| {
        let Some(vrs) = (unsafe { slice(vr, nvr) }) else {
            return inst.error(&format!(
                "{func}: valueReferences is NULL with nValueReferences = {nvr}"
            ));
        };
        match vrs.first() {
            None => Status::Ok,
            Some(v) => inst.error(&format!(
                "{func}: unknown value reference {v} (this model has no variables of that type)"
            )),
        }
    })
}

/// A function of an interface or capability this FMU does not have.
pub fn unsupported<M: FmuModel>(c: fmi3Instance, func: &str, why: &str) -> fmi3Status {
    guarded::<M>(c, func, ANY, |inst| inst.error(&format!("{func}: {why}")))
}

/// The getters' and setters' states, for the macro.
pub const GET_STATES: &[State] = GETTABLE;
pub const SET_STATES: &[State] = SETTABLE;

pub fn fmi3GetFMUState<M: FmuModel>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    get_fmu_state::<M>(c, "fmi3GetFMUState", state)
}

pub fn fmi3SetFMUState<M: FmuModel>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    set_fmu_state::<M>(c, "fmi3SetFMUState", state)
}

pub fn fmi3FreeFMUState<M: FmuModel>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    free_fmu_state::<M>(c, "fmi3FreeFMUState", state)
}

pub fn fmi3SerializedFMUStateSize<M: FmuModel>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    serialized_size::<M>(c, "fmi3SerializedFMUStateSize", Standard::Fmi3, state, size)
}

pub fn fmi3SerializeFMUState<M: FmuModel>(
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut u8,
    size: usize,
) -> fmi3Status {
    serialize_state::<M>(
        c,
        "fmi3SerializeFMUState",
        Standard::Fmi3,
        state,
        bytes,
        size,
    )
}

pub fn fmi3DeserializeFMUState<M: FmuModel>(
    c: fmi3Instance,
    bytes: *const u8,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    deserialize_state::<M>(
        c,
        "fmi3DeserializeFMUState",
        Standard::Fmi3,
        bytes,
        size,
        state,
    )
}

#[allow(clippy::too_many_arguments)]
pub unsafe fn fmi3DoStep<M: FmuModel>(
    c: fmi3Instance,
    t: fmi3Float64,
    h: fmi3Float64,
    _no_set_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    guarded::<M>(c, "fmi3DoStep", &[StepComplete], |inst| {
        if event_handling_needed.is_null()
            || terminate_simulation.is_null()
            || early_return.is_null()
            || last_successful_time.is_null()
        {
            return inst.error(
                "fmi3DoStep: eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime is NULL",
            );
        }
        let status = inst.do_step(t, h);
        // SAFETY: the host's writable outputs, checked non-NULL above.
        unsafe {
            *event_handling_needed = false;
            *early_return = false;
            // a step the law could not finish (fmi3Discard) ends what this instance can do
            *terminate_simulation = status == Status::Discard;
            *last_successful_time = inst.last_successful_time;
        }
        status
    })
}

/// Export every FMI 3.0 function of the model `$model` (a type implementing [`FmuModel`]) from
/// this crate: invoke once, in the cdylib crate of that FMU.
#[macro_export]
macro_rules! export_fmi3 {
    (@none_get $m:ty, $name:ident, $t:ty) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: $crate::abi3::fmi3Instance, vr: *const $crate::abi3::fmi3ValueReference,
            nvr: usize, _v: *mut $t, _nv: usize,
        ) -> $crate::abi3::fmi3Status {
            $crate::abi3::no_such_type3::<$m>(c, stringify!($name), $crate::abi3::GET_STATES, vr, nvr)
        }
    };
    (@none_set $m:ty, $name:ident, $t:ty) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: $crate::abi3::fmi3Instance, vr: *const $crate::abi3::fmi3ValueReference,
            nvr: usize, _v: *const $t, _nv: usize,
        ) -> $crate::abi3::fmi3Status {
            $crate::abi3::no_such_type3::<$m>(c, stringify!($name), $crate::abi3::SET_STATES, vr, nvr)
        }
    };
    (@unsupported $m:ty, $name:ident, ($($arg:ident: $t:ty),*), $why:expr) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: $crate::abi3::fmi3Instance, $($arg: $t),*
        ) -> $crate::abi3::fmi3Status {
            $crate::abi3::unsupported::<$m>(c, stringify!($name), $why)
        }
    };
    (@unsupported0 $m:ty, $name:ident, $why:expr) => {
        $crate::export_fmi3!(@unsupported $m, $name, (), $why);
    };
    (@unsupported_f64in $m:ty, $name:ident) => {
        $crate::export_fmi3!(@unsupported $m, $name, (_x: *const ::std::ffi::c_double, _n: usize),
            "a Model Exchange function: this FMU is Co-Simulation only");
    };
    (@unsupported_f64out $m:ty, $name:ident) => {
        $crate::export_fmi3!(@unsupported $m, $name, (_x: *mut ::std::ffi::c_double, _n: usize),
            "a Model Exchange function: this FMU is Co-Simulation only");
    };
    (@unsupported_count $m:ty, $name:ident) => {
        $crate::export_fmi3!(@unsupported $m, $name, (_n: *mut usize),
            "a Model Exchange function: this FMU is Co-Simulation only");
    };
    ($model:ty) => {
        // the shared tables and descriptions freed when the host unloads the library
        $crate::free_at_unload!();
        const _: () = {
            use $crate::abi3::*;
            use ::std::ffi::{c_char, c_double, c_int, c_void};
            type M = $model;
            type VR = fmi3ValueReference;

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetVersion() -> *const c_char {
                $crate::abi3::fmi3GetVersion::<M>()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: fmi3Instance, on: fmi3Boolean, n: usize, cats: *const fmi3String,
            ) -> fmi3Status {
                unsafe { $crate::abi3::fmi3SetDebugLogging::<M>(c, on, n, cats) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                name: fmi3String, token: fmi3String, res: fmi3String, visible: fmi3Boolean,
                logging: fmi3Boolean, env: *mut c_void,
                log: Option<$crate::instance::Logger3>,
            ) -> fmi3Instance {
                unsafe {
                    $crate::abi3::fmi3InstantiateModelExchange::<M>(
                        name, token, res, visible, logging, env, log,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: fmi3String, token: fmi3String, res: fmi3String, visible: fmi3Boolean,
                logging: fmi3Boolean, event_mode: fmi3Boolean, early: fmi3Boolean,
                required: *const VR, n_required: usize, env: *mut c_void,
                log: Option<$crate::instance::Logger3>, intermediate: *mut c_void,
            ) -> fmi3Instance {
                unsafe {
                    $crate::abi3::fmi3InstantiateCoSimulation::<M>(
                        name, token, res, visible, logging, event_mode, early, required,
                        n_required, env, log, intermediate,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                name: fmi3String, token: fmi3String, res: fmi3String, visible: fmi3Boolean,
                logging: fmi3Boolean, env: *mut c_void,
                log: Option<$crate::instance::Logger3>, clock: *mut c_void,
                lock: *mut c_void, unlock: *mut c_void,
            ) -> fmi3Instance {
                unsafe {
                    $crate::abi3::fmi3InstantiateScheduledExecution::<M>(
                        name, token, res, visible, logging, env, log, clock, lock, unlock,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
                unsafe { $crate::abi3::fmi3FreeInstance::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: fmi3Instance, tol_def: fmi3Boolean, tol: c_double, start: c_double,
                stop_def: fmi3Boolean, stop: c_double,
            ) -> fmi3Status {
                $crate::abi3::fmi3EnterInitializationMode::<M>(c, tol_def, tol, start, stop_def, stop)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status {
                $crate::abi3::fmi3ExitInitializationMode::<M>(c)
            }
            $crate::export_fmi3!(@unsupported0 M, fmi3EnterEventMode, "this FMU has no event mode (hasEventMode = false)");
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Terminate(c: fmi3Instance) -> fmi3Status {
                $crate::abi3::fmi3Terminate::<M>(c)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Reset(c: fmi3Instance) -> fmi3Status {
                $crate::abi3::fmi3Reset::<M>(c)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFloat64(
                c: fmi3Instance, vr: *const VR, nvr: usize, v: *mut c_double, nv: usize,
            ) -> fmi3Status {
                $crate::abi3::fmi3GetFloat64::<M>(c, vr, nvr, v, nv)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt32(
                c: fmi3Instance, vr: *const VR, nvr: usize, v: *mut i32, nv: usize,
            ) -> fmi3Status {
                $crate::abi3::fmi3GetInt32::<M>(c, vr, nvr, v, nv)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt64(
                c: fmi3Instance, vr: *const VR, nvr: usize, v: *mut i64, nv: usize,
            ) -> fmi3Status {
                $crate::abi3::fmi3GetInt64::<M>(c, vr, nvr, v, nv)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFloat64(
                c: fmi3Instance, vr: *const VR, nvr: usize, v: *const c_double, nv: usize,
            ) -> fmi3Status {
                $crate::abi3::fmi3SetFloat64::<M>(c, vr, nvr, v, nv)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt32(
                c: fmi3Instance, vr: *const VR, nvr: usize, v: *const i32, nv: usize,
            ) -> fmi3Status {
                $crate::abi3::fmi3SetInt32::<M>(c, vr, nvr, v, nv)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt64(
                c: fmi3Instance, vr: *const VR, nvr: usize, v: *const i64, nv: usize,
            ) -> fmi3Status {
                $crate::abi3::fmi3SetInt64::<M>(c, vr, nvr, v, nv)
            }
            $crate::export_fmi3!(@none_get M, fmi3GetFloat32, f32);
            $crate::export_fmi3!(@none_get M, fmi3GetInt8, i8);
            $crate::export_fmi3!(@none_get M, fmi3GetUInt8, u8);
            $crate::export_fmi3!(@none_get M, fmi3GetInt16, i16);
            $crate::export_fmi3!(@none_get M, fmi3GetUInt16, u16);
            $crate::export_fmi3!(@none_get M, fmi3GetUInt32, u32);
            $crate::export_fmi3!(@none_get M, fmi3GetUInt64, u64);
            $crate::export_fmi3!(@none_get M, fmi3GetBoolean, fmi3Boolean);
            $crate::export_fmi3!(@none_get M, fmi3GetString, fmi3String);
            $crate::export_fmi3!(@none_set M, fmi3SetFloat32, f32);
            $crate::export_fmi3!(@none_set M, fmi3SetInt8, i8);
            $crate::export_fmi3!(@none_set M, fmi3SetUInt8, u8);
            $crate::export_fmi3!(@none_set M, fmi3SetInt16, i16);
            $crate::export_fmi3!(@none_set M, fmi3SetUInt16, u16);
            $crate::export_fmi3!(@none_set M, fmi3SetUInt32, u32);
            $crate::export_fmi3!(@none_set M, fmi3SetUInt64, u64);
            $crate::export_fmi3!(@none_set M, fmi3SetBoolean, fmi3Boolean);
            $crate::export_fmi3!(@none_set M, fmi3SetString, fmi3String);
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBinary(
                c: fmi3Instance, vr: *const VR, nvr: usize, _sizes: *mut usize,
                _v: *mut *const u8, _nv: usize,
            ) -> fmi3Status {
                no_such_type3::<M>(c, "fmi3GetBinary", GET_STATES, vr, nvr)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBinary(
                c: fmi3Instance, vr: *const VR, nvr: usize, _sizes: *const usize,
                _v: *const *const u8, _nv: usize,
            ) -> fmi3Status {
                no_such_type3::<M>(c, "fmi3SetBinary", SET_STATES, vr, nvr)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetClock(
                c: fmi3Instance, vr: *const VR, nvr: usize, _v: *mut fmi3Boolean,
            ) -> fmi3Status {
                no_such_type3::<M>(c, "fmi3GetClock", GET_STATES, vr, nvr)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetClock(
                c: fmi3Instance, vr: *const VR, nvr: usize, _v: *const fmi3Boolean,
            ) -> fmi3Status {
                no_such_type3::<M>(c, "fmi3SetClock", SET_STATES, vr, nvr)
            }
            $crate::export_fmi3!(@unsupported M, fmi3GetNumberOfVariableDependencies, (_vr: VR, _n: *mut usize), "not provided (providesPerElementDependencies = false)");
            $crate::export_fmi3!(@unsupported M, fmi3GetVariableDependencies, (_dependent: VR, _element_dependent: *mut usize, _independents: *mut VR, _element_independent: *mut usize, _kinds: *mut c_int, _n: usize), "not provided (providesPerElementDependencies = false)");
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
                $crate::abi3::fmi3GetFMUState::<M>(c, s)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFMUState(c: fmi3Instance, s: fmi3FMUState) -> fmi3Status {
                $crate::abi3::fmi3SetFMUState::<M>(c, s)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
                $crate::abi3::fmi3FreeFMUState::<M>(c, s)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                c: fmi3Instance, s: fmi3FMUState, size: *mut usize,
            ) -> fmi3Status {
                $crate::abi3::fmi3SerializedFMUStateSize::<M>(c, s, size)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: fmi3Instance, s: fmi3FMUState, bytes: *mut u8, size: usize,
            ) -> fmi3Status {
                $crate::abi3::fmi3SerializeFMUState::<M>(c, s, bytes, size)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: fmi3Instance, bytes: *const u8, size: usize, s: *mut fmi3FMUState,
            ) -> fmi3Status {
                $crate::abi3::fmi3DeserializeFMUState::<M>(c, bytes, size, s)
            }
            $crate::export_fmi3!(@unsupported M, fmi3GetDirectionalDerivative, (_u: *const VR, _nu: usize, _k: *const VR, _nk: usize, _seed: *const c_double, _ns: usize, _sens: *mut c_double, _nsens: usize), "not provided (providesDirectionalDerivatives = false)");
            $crate::export_fmi3!(@unsupported M, fmi3GetAdjointDerivative, (_u: *const VR, _nu: usize, _k: *const VR, _nk: usize, _seed: *const c_double, _ns: usize, _sens: *mut c_double, _nsens: usize), "not provided (providesAdjointDerivatives = false)");
            $crate::export_fmi3!(@unsupported0 M, fmi3EnterConfigurationMode, "this FMU has no structural parameters (no configuration mode)");
            $crate::export_fmi3!(@unsupported0 M, fmi3ExitConfigurationMode, "this FMU has no structural parameters (no configuration mode)");
            $crate::export_fmi3!(@unsupported M, fmi3GetIntervalDecimal, (_vr: *const VR, _n: usize, _i: *mut c_double, _q: *mut c_int), "this FMU has no clocks");
            $crate::export_fmi3!(@unsupported M, fmi3GetIntervalFraction, (_vr: *const VR, _n: usize, _c: *mut u64, _r: *mut u64, _q: *mut c_int), "this FMU has no clocks");
            $crate::export_fmi3!(@unsupported M, fmi3GetShiftDecimal, (_vr: *const VR, _n: usize, _s: *mut c_double), "this FMU has no clocks");
            $crate::export_fmi3!(@unsupported M, fmi3GetShiftFraction, (_vr: *const VR, _n: usize, _c: *mut u64, _r: *mut u64), "this FMU has no clocks");
            $crate::export_fmi3!(@unsupported M, fmi3SetIntervalDecimal, (_vr: *const VR, _n: usize, _i: *const c_double), "this FMU has no clocks");
            $crate::export_fmi3!(@unsupported M, fmi3SetIntervalFraction, (_vr: *const VR, _n: usize, _c: *const u64, _r: *const u64), "this FMU has no clocks");
            $crate::export_fmi3!(@unsupported M, fmi3SetShiftDecimal, (_vr: *const VR, _n: usize, _s: *const c_double), "this FMU has no clocks");
            $crate::export_fmi3!(@unsupported M, fmi3SetShiftFraction, (_vr: *const VR, _n: usize, _c: *const u64, _r: *const u64), "this FMU has no clocks");
            $crate::export_fmi3!(@unsupported0 M, fmi3EvaluateDiscreteStates, "not provided (providesEvaluateDiscreteStates = false)");
            $crate::export_fmi3!(@unsupported M, fmi3UpdateDiscreteStates, (_a: *mut fmi3Boolean, _b: *mut fmi3Boolean, _d: *mut fmi3Boolean, _e: *mut fmi3Boolean, _f: *mut fmi3Boolean, _g: *mut c_double), "this FMU has no event mode (hasEventMode = false)");
            $crate::export_fmi3!(@unsupported0 M, fmi3EnterContinuousTimeMode, "a Model Exchange function: this FMU is Co-Simulation only");
            $crate::export_fmi3!(@unsupported M, fmi3CompletedIntegratorStep, (_no_set: fmi3Boolean, _enter: *mut fmi3Boolean, _terminate: *mut fmi3Boolean), "a Model Exchange function: this FMU is Co-Simulation only");
            $crate::export_fmi3!(@unsupported M, fmi3SetTime, (_t: c_double), "a Model Exchange function: this FMU is Co-Simulation only");
            $crate::export_fmi3!(@unsupported_f64in M, fmi3SetContinuousStates);
            $crate::export_fmi3!(@unsupported_f64out M, fmi3GetContinuousStateDerivatives);
            $crate::export_fmi3!(@unsupported_f64out M, fmi3GetEventIndicators);
            $crate::export_fmi3!(@unsupported_f64out M, fmi3GetContinuousStates);
            $crate::export_fmi3!(@unsupported_f64out M, fmi3GetNominalsOfContinuousStates);
            $crate::export_fmi3!(@unsupported_count M, fmi3GetNumberOfEventIndicators);
            $crate::export_fmi3!(@unsupported_count M, fmi3GetNumberOfContinuousStates);
            $crate::export_fmi3!(@unsupported0 M, fmi3EnterStepMode, "this FMU has no event mode: it is in step mode after fmi3ExitInitializationMode");
            $crate::export_fmi3!(@unsupported M, fmi3GetOutputDerivatives, (_vr: *const VR, _nvr: usize, _order: *const i32, _v: *mut c_double, _nv: usize), "not supported (maxOutputDerivativeOrder = 0)");
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DoStep(
                c: fmi3Instance, t: c_double, h: c_double, no_set: fmi3Boolean,
                event: *mut fmi3Boolean, terminate: *mut fmi3Boolean,
                early: *mut fmi3Boolean, last: *mut c_double,
            ) -> fmi3Status {
                unsafe { $crate::abi3::fmi3DoStep::<M>(c, t, h, no_set, event, terminate, early, last) }
            }
            $crate::export_fmi3!(@unsupported M, fmi3ActivateModelPartition, (_clock: VR, _t: c_double), "a Scheduled Execution function: this FMU is Co-Simulation only");
        };
    };
}
