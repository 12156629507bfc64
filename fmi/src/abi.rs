//! The FMI 2.0 Co-Simulation C ABI: all 34 functions, generic over the model. Each one converts
//! pointers, checks them, checks the call against the state machine, and runs the safe code in
//! `instance.rs` inside `catch_unwind`. A panic becomes fmi2Error on that instance with the
//! message in its log; nothing unwinds into the host.
//!
//! An FMU crate exports them for its model with [`crate::export_fmi2!`]: one cdylib, one model.
#![allow(non_snake_case, non_camel_case_types, clippy::missing_safety_doc)]

use crate::instance::{
    Instance, LogSink, Logger, MAGIC, Snapshot, Standard, State, Status, emit, resource_path,
};
use crate::model::{FmuModel, check_vr};
use crate::snapshot;
use crate::variables::Kind;
use std::ffi::{CStr, CString, c_char, c_double, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

pub type fmi2Component = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Boolean = c_int;
pub type fmi2String = *const c_char;
pub type fmi2Status = c_int;

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct fmi2CallbackFunctions {
    pub logger: Option<Logger>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    pub component_environment: *mut c_void,
}

use State::*;
/// States in which each group of calls is allowed (FMI 2.0.4, Table in 4.2.4).
pub(crate) const SETTABLE: &[State] = &[Instantiated, InitializationMode, StepComplete];
pub(crate) const GETTABLE: &[State] = &[
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
pub(crate) const STATE_IO: &[State] = &[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
pub(crate) const STATUS_QUERY: &[State] = &[StepComplete, StepFailed, Terminated];
pub(crate) const ANY: &[State] = STATE_IO;

pub(crate) fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// The instance behind `c`, if it is one of ours and alive.
pub(crate) unsafe fn instance<'a, M: FmuModel>(
    c: fmi2Component,
    func: &str,
) -> Option<&'a mut Instance<M>> {
    if c.is_null() {
        eprintln!("qsls FMU: {func} called with a NULL instance");
        return None;
    }
    // SAFETY: the host passes back the pointer fmi2Instantiate returned; the magic catches a
    // freed or foreign pointer in the common cases.
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
    if inst.magic != MAGIC {
        eprintln!("qsls FMU: {func} called with a pointer that is not a live instance");
        return None;
    }
    Some(inst)
}

/// The guard every exported function runs in.
pub(crate) fn guarded<M: FmuModel>(
    c: fmi2Component,
    func: &str,
    allowed: &[State],
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> fmi2Status {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: see `instance`.
        let Some(inst) = (unsafe { instance::<M>(c, func) }) else {
            return Status::Error;
        };
        if !allowed.contains(&inst.state) {
            // An illegal call is refused and the instance stays as it was.
            return inst.error(&format!(
                "{func}: not allowed in state {:?} (illegal call sequence)",
                inst.state
            ));
        }
        inst.log(Status::Ok, "logCalls", func);
        let status = match catch_unwind(AssertUnwindSafe(|| body(&mut *inst))) {
            Ok(s) => s,
            Err(p) => inst.error(&format!("{func}: internal error: {}", panic_message(&*p))),
        };
        if status == Status::Error {
            inst.state = State::Error;
        }
        status
    }));
    outcome.unwrap_or(Status::Error) as fmi2Status
}

/// A slice from a C array, None if the pointer is NULL while `n > 0`.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the host promises `n` valid elements at `p`.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the host promises `n` writable elements at `p`.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

pub(crate) unsafe fn string(p: fmi2String) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: the host passes NUL-terminated strings.
    Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

pub fn fmi2GetTypesPlatform<M: FmuModel>() -> *const c_char {
    c"default".as_ptr()
}

pub fn fmi2GetVersion<M: FmuModel>() -> *const c_char {
    c"2.0".as_ptr()
}

pub unsafe fn fmi2Instantiate<M: FmuModel>(
    instance_name: fmi2String,
    fmu_type: c_int,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let made = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            eprintln!("qsls FMU: fmi2Instantiate: the callback functions pointer is NULL");
            return std::ptr::null_mut();
        }
        // SAFETY: non-NULL, points to the host's fmi2CallbackFunctions.
        let f = unsafe { &*functions };
        let sink = LogSink::fmi2(f.logger, f.component_environment);
        let fail = |name: &str, msg: &str| {
            emit(
                &sink,
                &CString::new(name).unwrap_or_default(),
                Status::Error,
                "logStatusError",
                msg,
            );
            std::ptr::null_mut()
        };
        // SAFETY: NUL-terminated strings from the host (or NULL, handled).
        let Some(name) = (unsafe { string(instance_name) }) else {
            return fail("?", "fmi2Instantiate: instanceName is NULL");
        };
        if fmu_type != 1 {
            return fail(
                &name,
                &format!(
                    "fmi2Instantiate: fmuType {fmu_type}: this FMU supports Co-Simulation (1) only"
                ),
            );
        }
        let ours = M::guid();
        match unsafe { string(fmu_guid) } {
            Some(g) if g == ours => {}
            Some(g) => {
                return fail(
                    &name,
                    &format!("fmi2Instantiate: GUID {g} does not match this FMU's {ours}"),
                );
            }
            None => return fail(&name, "fmi2Instantiate: fmuGUID is NULL"),
        }
        let mut inst = Box::new(Instance::<M>::new(&name, sink, logging_on != 0));
        let location = unsafe { string(fmu_resource_location) }.unwrap_or_default();
        inst.resources = resource_path(&location);
        if inst.resources.is_none() && !location.is_empty() {
            inst.log(Status::Warning, "logStatusWarning", &format!("fmuResourceLocation '{location}' is not a local file URI (this FMU needs no resources)"));
        }
        inst.log(Status::Ok, "logEvents", "instantiated");
        Box::into_raw(inst) as fmi2Component
    }));
    made.unwrap_or(std::ptr::null_mut())
}

pub unsafe fn fmi2FreeInstance<M: FmuModel>(c: fmi2Component) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if let Some(inst) = unsafe { instance::<M>(c, "fmi2FreeInstance") } {
            inst.magic = 0;
            // SAFETY: made by Box::into_raw in fmi2Instantiate, freed once (magic now cleared).
            drop(unsafe { Box::from_raw(c as *mut Instance<M>) });
        }
    }));
}

pub unsafe fn fmi2SetDebugLogging<M: FmuModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    guarded::<M>(c, "fmi2SetDebugLogging", ANY, |inst| {
        let Some(cats) = (unsafe { slice(categories, n) }) else {
            return inst.error("fmi2SetDebugLogging: categories is NULL");
        };
        let mut names = Vec::with_capacity(n);
        for &p in cats {
            match unsafe { string(p) } {
                Some(s) => names.push(s),
                None => return inst.error("fmi2SetDebugLogging: a category is NULL"),
            }
        }
        inst.set_debug_logging(logging_on != 0, &names)
    })
}

pub fn fmi2SetupExperiment<M: FmuModel>(
    c: fmi2Component,
    _tol_defined: fmi2Boolean,
    _tol: c_double,
    start: c_double,
    _stop_defined: fmi2Boolean,
    _stop: c_double,
) -> fmi2Status {
    guarded::<M>(c, "fmi2SetupExperiment", &[Instantiated], |inst| {
        inst.setup_experiment(start)
    })
}

pub fn fmi2EnterInitializationMode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    guarded::<M>(c, "fmi2EnterInitializationMode", &[Instantiated], |inst| {
        inst.state = InitializationMode;
        Status::Ok
    })
}

pub fn fmi2ExitInitializationMode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    guarded::<M>(
        c,
        "fmi2ExitInitializationMode",
        &[InitializationMode],
        |inst| inst.exit_initialization_mode(),
    )
}

pub fn fmi2Terminate<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    guarded::<M>(c, "fmi2Terminate", &[StepComplete, StepFailed], |inst| {
        inst.state = Terminated;
        inst.log(Status::Ok, "logEvents", "terminated");
        Status::Ok
    })
}

pub fn fmi2Reset<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    guarded::<M>(c, "fmi2Reset", ANY, |inst| inst.reset())
}

fn get_values<M: FmuModel, T>(
    c: fmi2Component,
    func: &str,
    kind: Kind,
    vr: *const fmi2ValueReference,
    nvr: usize,
    out: *mut T,
    conv: fn(f64) -> T,
) -> fmi2Status {
    guarded::<M>(c, func, GETTABLE, |inst| {
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(out, nvr) })
        else {
            return inst.error(&format!("{func}: vr or value is NULL with nvr = {nvr}"));
        };
        for (&v, o) in vrs.iter().zip(out.iter_mut()) {
            match check_vr(M::variables(), v, kind) {
                Ok(i) => *o = conv(inst.model.values()[i]),
                Err(e) => return inst.error(&format!("{func}: {e}")),
            }
        }
        Status::Ok
    })
}

fn set_values<M: FmuModel, T: Copy>(
    c: fmi2Component,
    func: &str,
    kind: Kind,
    vr: *const fmi2ValueReference,
    nvr: usize,
    values: *const T,
    conv: fn(&[T]) -> std::borrow::Cow<'_, [f64]>,
) -> fmi2Status {
    guarded::<M>(c, func, SETTABLE, |inst| {
        let (Some(vrs), Some(vals)) = (unsafe { slice(vr, nvr) }, unsafe { slice(values, nvr) })
        else {
            return inst.error(&format!("{func}: vr or value is NULL with nvr = {nvr}"));
        };
        inst.set(func, kind, vrs, &conv(vals))
    })
}

pub fn fmi2GetReal<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut c_double,
) -> fmi2Status {
    get_values::<M, _>(c, "fmi2GetReal", Kind::Real, vr, nvr, value, |v| v)
}

pub fn fmi2GetInteger<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut c_int,
) -> fmi2Status {
    get_values::<M, _>(c, "fmi2GetInteger", Kind::Integer, vr, nvr, value, |v| {
        v as c_int
    })
}

pub fn fmi2SetReal<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const c_double,
) -> fmi2Status {
    set_values::<M, _>(c, "fmi2SetReal", Kind::Real, vr, nvr, value, |v| {
        std::borrow::Cow::Borrowed(v)
    })
}

pub fn fmi2SetInteger<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const c_int,
) -> fmi2Status {
    set_values::<M, _>(c, "fmi2SetInteger", Kind::Integer, vr, nvr, value, |v| {
        v.iter().map(|&x| x as f64).collect()
    })
}

/// This model has no Boolean or String variables: any value reference is unknown.
fn no_such_type<M: FmuModel>(
    c: fmi2Component,
    func: &str,
    states: &[State],
    vr: *const fmi2ValueReference,
    nvr: usize,
) -> fmi2Status {
    guarded::<M>(c, func, states, |inst| {
        let Some(vrs) = (unsafe { slice(vr, nvr) }) else {
            return inst.error(&format!("{func}: vr is NULL with nvr = {nvr}"));
        };
        match vrs.first() {
            None => Status::Ok,
            Some(v) => inst.error(&format!(
                "{func}: unknown value reference {v} (this model has no variables of that type)"
            )),
        }
    })
}

pub fn fmi2GetBoolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2Boolean,
) -> fmi2Status {
    no_such_type::<M>(c, "fmi2GetBoolean", GETTABLE, vr, nvr)
}

pub fn fmi2SetBoolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2Boolean,
) -> fmi2Status {
    no_such_type::<M>(c, "fmi2SetBoolean", SETTABLE, vr, nvr)
}

pub fn fmi2GetString<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2String,
) -> fmi2Status {
    no_such_type::<M>(c, "fmi2GetString", GETTABLE, vr, nvr)
}

pub fn fmi2SetString<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2String,
) -> fmi2Status {
    no_such_type::<M>(c, "fmi2SetString", SETTABLE, vr, nvr)
}

/// The FMU-state functions of both standards (`fmi2GetFMUstate` / `fmi3GetFMUState`, ...): the
/// same snapshots, named by `func` in the log, serialised in `standard`'s format.
pub(crate) fn get_fmu_state<M: FmuModel>(
    c: *mut c_void,
    func: &str,
    state: *mut *mut c_void,
) -> c_int {
    guarded::<M>(c, func, STATE_IO, |inst| {
        if state.is_null() {
            return inst.error(&format!("{func}: FMUstate is NULL"));
        }
        let snap = inst.snapshot();
        // SAFETY: non-NULL pointer to the host's FMU state; a non-NULL value is one we made.
        unsafe {
            if (*state).is_null() {
                *state = Box::into_raw(Box::new(snap)) as *mut c_void;
            } else {
                *(*state as *mut Snapshot<M>) = snap;
            }
        }
        Status::Ok
    })
}

pub(crate) fn set_fmu_state<M: FmuModel>(c: *mut c_void, func: &str, state: *mut c_void) -> c_int {
    guarded::<M>(c, func, STATE_IO, |inst| {
        if state.is_null() {
            return inst.error(&format!("{func}: FMUstate is NULL"));
        }
        // SAFETY: made by the get or deserialise function.
        let snap = unsafe { &*(state as *const Snapshot<M>) };
        inst.restore(snap);
        Status::Ok
    })
}

pub(crate) fn free_fmu_state<M: FmuModel>(
    c: *mut c_void,
    func: &str,
    state: *mut *mut c_void,
) -> c_int {
    guarded::<M>(c, func, STATE_IO, |inst| {
        if state.is_null() {
            return inst.error(&format!("{func}: FMUstate is NULL"));
        }
        // SAFETY: a value we made (or NULL, which is allowed and means nothing to free).
        unsafe {
            if !(*state).is_null() {
                drop(Box::from_raw(*state as *mut Snapshot<M>));
                *state = std::ptr::null_mut();
            }
        }
        Status::Ok
    })
}

pub(crate) fn serialized_size<M: FmuModel>(
    c: *mut c_void,
    func: &str,
    standard: Standard,
    state: *mut c_void,
    size: *mut usize,
) -> c_int {
    guarded::<M>(c, func, STATE_IO, |inst| {
        if state.is_null() || size.is_null() {
            return inst.error(&format!("{func}: FMUstate or size is NULL"));
        }
        // SAFETY: a snapshot we made; `size` is the host's writable size_t.
        unsafe { *size = snapshot::serialize_as(standard, &*(state as *const Snapshot<M>)).len() };
        Status::Ok
    })
}

pub(crate) fn serialize_state<M: FmuModel>(
    c: *mut c_void,
    func: &str,
    standard: Standard,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> c_int {
    guarded::<M>(c, func, STATE_IO, |inst| {
        if state.is_null() {
            return inst.error(&format!("{func}: FMUstate is NULL"));
        }
        // SAFETY: a snapshot we made.
        let data = snapshot::serialize_as(standard, unsafe { &*(state as *const Snapshot<M>) });
        if size != data.len() {
            return inst.error(&format!(
                "{func}: size {size} but the state needs {} bytes",
                data.len()
            ));
        }
        let Some(out) = (unsafe { slice_mut(bytes, size) }) else {
            return inst.error(&format!("{func}: serializedState is NULL"));
        };
        out.copy_from_slice(&data);
        Status::Ok
    })
}

pub(crate) fn deserialize_state<M: FmuModel>(
    c: *mut c_void,
    func: &str,
    standard: Standard,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> c_int {
    guarded::<M>(c, func, STATE_IO, |inst| {
        let Some(data) = (unsafe { slice(bytes, size) }) else {
            return inst.error(&format!("{func}: serializedState is NULL"));
        };
        if state.is_null() {
            return inst.error(&format!("{func}: FMUstate is NULL"));
        }
        match snapshot::deserialize_as::<M>(standard, data) {
            Ok(snap) => {
                // SAFETY: the host's writable FMU state; a non-NULL value is one we made.
                unsafe {
                    if (*state).is_null() {
                        *state = Box::into_raw(Box::new(snap)) as *mut c_void;
                    } else {
                        *(*state as *mut Snapshot<M>) = snap;
                    }
                }
                Status::Ok
            }
            Err(e) => inst.error(&format!("{func}: {e}")),
        }
    })
}

pub fn fmi2GetFMUstate<M: FmuModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    get_fmu_state::<M>(c, "fmi2GetFMUstate", state)
}

pub fn fmi2SetFMUstate<M: FmuModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    set_fmu_state::<M>(c, "fmi2SetFMUstate", state)
}

pub fn fmi2FreeFMUstate<M: FmuModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    free_fmu_state::<M>(c, "fmi2FreeFMUstate", state)
}

pub fn fmi2SerializedFMUstateSize<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    serialized_size::<M>(c, "fmi2SerializedFMUstateSize", Standard::Fmi2, state, size)
}

pub fn fmi2SerializeFMUstate<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut c_char,
    size: usize,
) -> fmi2Status {
    serialize_state::<M>(
        c,
        "fmi2SerializeFMUstate",
        Standard::Fmi2,
        state,
        bytes as *mut u8,
        size,
    )
}

pub fn fmi2DeSerializeFMUstate<M: FmuModel>(
    c: fmi2Component,
    bytes: *const c_char,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    deserialize_state::<M>(
        c,
        "fmi2DeSerializeFMUstate",
        Standard::Fmi2,
        bytes as *const u8,
        size,
        state,
    )
}

pub fn fmi2GetDirectionalDerivative<M: FmuModel>(
    c: fmi2Component,
    _u: *const fmi2ValueReference,
    _nu: usize,
    _k: *const fmi2ValueReference,
    _nk: usize,
    _dk: *const c_double,
    _du: *mut c_double,
) -> fmi2Status {
    guarded::<M>(c, "fmi2GetDirectionalDerivative", ANY, |inst| {
        inst.error(
            "fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative = false)",
        )
    })
}

pub fn fmi2SetRealInputDerivatives<M: FmuModel>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const c_int,
    _value: *const c_double,
) -> fmi2Status {
    guarded::<M>(c, "fmi2SetRealInputDerivatives", ANY, |inst| {
        inst.error("fmi2SetRealInputDerivatives: not supported (canInterpolateInputs = false)")
    })
}

pub fn fmi2GetRealOutputDerivatives<M: FmuModel>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const c_int,
    _value: *mut c_double,
) -> fmi2Status {
    guarded::<M>(c, "fmi2GetRealOutputDerivatives", ANY, |inst| {
        inst.error("fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder = 0)")
    })
}

pub fn fmi2DoStep<M: FmuModel>(
    c: fmi2Component,
    t: c_double,
    h: c_double,
    _no_set_prior: fmi2Boolean,
) -> fmi2Status {
    guarded::<M>(c, "fmi2DoStep", &[StepComplete], |inst| inst.do_step(t, h))
}

pub fn fmi2CancelStep<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    guarded::<M>(c, "fmi2CancelStep", ANY, |inst| {
        inst.error("fmi2CancelStep: fmi2DoStep is synchronous here; there is nothing to cancel")
    })
}

/// `fmi2StatusKind` values.
const DO_STEP_STATUS: c_int = 0;
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;

pub fn fmi2GetStatus<M: FmuModel>(c: fmi2Component, kind: c_int, value: *mut c_int) -> fmi2Status {
    guarded::<M>(c, "fmi2GetStatus", STATUS_QUERY, |inst| {
        if value.is_null() {
            return inst.error("fmi2GetStatus: value is NULL");
        }
        if kind != DO_STEP_STATUS {
            return Status::Discard;
        }
        unsafe { *value = inst.last_step as c_int };
        Status::Ok
    })
}

pub fn fmi2GetRealStatus<M: FmuModel>(
    c: fmi2Component,
    kind: c_int,
    value: *mut c_double,
) -> fmi2Status {
    guarded::<M>(c, "fmi2GetRealStatus", STATUS_QUERY, |inst| {
        if value.is_null() {
            return inst.error("fmi2GetRealStatus: value is NULL");
        }
        if kind != LAST_SUCCESSFUL_TIME {
            return Status::Discard;
        }
        unsafe { *value = inst.last_successful_time };
        Status::Ok
    })
}

pub fn fmi2GetIntegerStatus<M: FmuModel>(
    c: fmi2Component,
    _kind: c_int,
    _value: *mut c_int,
) -> fmi2Status {
    guarded::<M>(c, "fmi2GetIntegerStatus", STATUS_QUERY, |_| Status::Discard)
}

pub fn fmi2GetBooleanStatus<M: FmuModel>(
    c: fmi2Component,
    kind: c_int,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    guarded::<M>(c, "fmi2GetBooleanStatus", STATUS_QUERY, |inst| {
        if value.is_null() {
            return inst.error("fmi2GetBooleanStatus: value is NULL");
        }
        if kind != TERMINATED {
            return Status::Discard;
        }
        // The controller never asks the master to end the simulation.
        unsafe { *value = 0 };
        Status::Ok
    })
}

pub fn fmi2GetStringStatus<M: FmuModel>(
    c: fmi2Component,
    _kind: c_int,
    _value: *mut fmi2String,
) -> fmi2Status {
    guarded::<M>(c, "fmi2GetStringStatus", STATUS_QUERY, |_| Status::Discard)
}

/// Export the 34 FMI 2.0 Co-Simulation functions of the model `$model` (a type implementing
/// [`FmuModel`]) from this crate: invoke once, in the cdylib crate of that FMU.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        // the shared tables and descriptions freed when the host unloads the library
        $crate::free_at_unload!();
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            unsafe { $crate::abi::fmi2GetTypesPlatform::<$model>() }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            unsafe { $crate::abi::fmi2GetVersion::<$model>() }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2Instantiate(
            instance_name: $crate::abi::fmi2String,
            fmu_type: ::std::ffi::c_int,
            fmu_guid: $crate::abi::fmi2String,
            fmu_resource_location: $crate::abi::fmi2String,
            functions: *const $crate::abi::fmi2CallbackFunctions,
            visible: $crate::abi::fmi2Boolean,
            logging_on: $crate::abi::fmi2Boolean,
        ) -> $crate::abi::fmi2Component {
            unsafe {
                $crate::abi::fmi2Instantiate::<$model>(
                    instance_name,
                    fmu_type,
                    fmu_guid,
                    fmu_resource_location,
                    functions,
                    visible,
                    logging_on,
                )
            }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::abi::fmi2Component) {
            unsafe { $crate::abi::fmi2FreeInstance::<$model>(c) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: $crate::abi::fmi2Component,
            logging_on: $crate::abi::fmi2Boolean,
            n: usize,
            categories: *const $crate::abi::fmi2String,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2SetDebugLogging::<$model>(c, logging_on, n, categories) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: $crate::abi::fmi2Component,
            tol_defined: $crate::abi::fmi2Boolean,
            tol: f64,
            start: f64,
            stop_defined: $crate::abi::fmi2Boolean,
            stop: f64,
        ) -> $crate::abi::fmi2Status {
            unsafe {
                $crate::abi::fmi2SetupExperiment::<$model>(
                    c,
                    tol_defined,
                    tol,
                    start,
                    stop_defined,
                    stop,
                )
            }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(
            c: $crate::abi::fmi2Component,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2EnterInitializationMode::<$model>(c) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(
            c: $crate::abi::fmi2Component,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2ExitInitializationMode::<$model>(c) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2Terminate(
            c: $crate::abi::fmi2Component,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2Terminate::<$model>(c) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2Reset(
            c: $crate::abi::fmi2Component,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2Reset::<$model>(c) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetReal(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *mut f64,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2GetReal::<$model>(c, vr, nvr, value) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *mut ::std::ffi::c_int,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2GetInteger::<$model>(c, vr, nvr, value) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetReal(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *const f64,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2SetReal::<$model>(c, vr, nvr, value) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *const ::std::ffi::c_int,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2SetInteger::<$model>(c, vr, nvr, value) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::abi::fmi2Boolean,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2GetBoolean::<$model>(c, vr, nvr, value) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::abi::fmi2Boolean,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2SetBoolean::<$model>(c, vr, nvr, value) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetString(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::abi::fmi2String,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2GetString::<$model>(c, vr, nvr, value) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetString(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::abi::fmi2String,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2SetString::<$model>(c, vr, nvr, value) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: $crate::abi::fmi2Component,
            state: *mut $crate::abi::fmi2FMUstate,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2GetFMUstate::<$model>(c, state) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: $crate::abi::fmi2Component,
            state: $crate::abi::fmi2FMUstate,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2SetFMUstate::<$model>(c, state) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: $crate::abi::fmi2Component,
            state: *mut $crate::abi::fmi2FMUstate,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2FreeFMUstate::<$model>(c, state) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: $crate::abi::fmi2Component,
            state: $crate::abi::fmi2FMUstate,
            size: *mut usize,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2SerializedFMUstateSize::<$model>(c, state, size) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: $crate::abi::fmi2Component,
            state: $crate::abi::fmi2FMUstate,
            bytes: *mut ::std::ffi::c_char,
            size: usize,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2SerializeFMUstate::<$model>(c, state, bytes, size) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: $crate::abi::fmi2Component,
            bytes: *const ::std::ffi::c_char,
            size: usize,
            state: *mut $crate::abi::fmi2FMUstate,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2DeSerializeFMUstate::<$model>(c, bytes, size, state) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: $crate::abi::fmi2Component,
            u: *const $crate::abi::fmi2ValueReference,
            nu: usize,
            k: *const $crate::abi::fmi2ValueReference,
            nk: usize,
            dk: *const f64,
            du: *mut f64,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2GetDirectionalDerivative::<$model>(c, u, nu, k, nk, dk, du) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            order: *const ::std::ffi::c_int,
            value: *const f64,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2SetRealInputDerivatives::<$model>(c, vr, nvr, order, value) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            order: *const ::std::ffi::c_int,
            value: *mut f64,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2GetRealOutputDerivatives::<$model>(c, vr, nvr, order, value) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2DoStep(
            c: $crate::abi::fmi2Component,
            t: f64,
            h: f64,
            no_set_prior: $crate::abi::fmi2Boolean,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2DoStep::<$model>(c, t, h, no_set_prior) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2CancelStep(
            c: $crate::abi::fmi2Component,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2CancelStep::<$model>(c) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: $crate::abi::fmi2Component,
            kind: ::std::ffi::c_int,
            value: *mut ::std::ffi::c_int,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2GetStatus::<$model>(c, kind, value) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: $crate::abi::fmi2Component,
            kind: ::std::ffi::c_int,
            value: *mut f64,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2GetRealStatus::<$model>(c, kind, value) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: $crate::abi::fmi2Component,
            kind: ::std::ffi::c_int,
            value: *mut ::std::ffi::c_int,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2GetIntegerStatus::<$model>(c, kind, value) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: $crate::abi::fmi2Component,
            kind: ::std::ffi::c_int,
            value: *mut $crate::abi::fmi2Boolean,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2GetBooleanStatus::<$model>(c, kind, value) }
        }
        #[unsafe(no_mangle)]
        #[allow(unused_unsafe, non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: $crate::abi::fmi2Component,
            kind: ::std::ffi::c_int,
            value: *mut $crate::abi::fmi2String,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::abi::fmi2GetStringStatus::<$model>(c, kind, value) }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::description::ModelInfo;
    use crate::model::StepFailure;
    use crate::variables::{Builder, Causality, Variability, Variables};
    use controller::fields::Bound;
    use std::sync::OnceLock;

    /// A model whose step panics.
    #[derive(Clone)]
    struct Panicky {
        values: Vec<f64>,
        time: f64,
    }

    impl FmuModel for Panicky {
        type Bind = ();
        fn info() -> &'static ModelInfo {
            static INFO: ModelInfo = ModelInfo {
                identifier: "Panicky",
                description: "test",
                generation_tool: "test",
                stop_time: 1.0,
                step_size: 0.1,
                html_intro: "",
            };
            &INFO
        }
        fn variables() -> &'static Variables<()> {
            static V: OnceLock<Variables<()>> = OnceLock::new();
            V.get_or_init(|| {
                let mut b = Builder::default();
                b.real(
                    "u",
                    Causality::Input,
                    Variability::Continuous,
                    "",
                    0.0,
                    Bound::FINITE,
                    "u",
                );
                b.finish()
            })
        }
        fn described() -> &'static crate::description::Described {
            static D: OnceLock<crate::description::Described> = OnceLock::new();
            D.get_or_init(|| crate::description::Described::new(Self::info(), Self::variables()))
        }
        fn described3() -> &'static crate::description::Described {
            static D: OnceLock<crate::description::Described> = OnceLock::new();
            D.get_or_init(|| crate::description::Described::new3(Self::info(), Self::variables()))
        }
        fn new() -> Self {
            Panicky {
                values: vec![0.0],
                time: 0.0,
            }
        }
        fn values(&self) -> &[f64] {
            &self.values
        }
        fn apply_set(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
            for (&vr, &v) in vrs.iter().zip(values) {
                self.values[vr as usize] = v;
            }
            Ok(())
        }
        fn set_start_time(&mut self, t0: f64) {
            self.time = t0;
        }
        fn start_time(&self) -> f64 {
            self.time
        }
        fn time(&self) -> f64 {
            self.time
        }
        fn initialize(&mut self) -> Result<(), String> {
            Ok(())
        }
        fn grid(&self) -> (&'static str, f64) {
            ("dt", 1.0)
        }
        fn do_step(&mut self, _t: f64, _h: f64) -> Result<(), StepFailure> {
            panic!("deliberate")
        }
        fn save_extra(&self) -> Vec<u8> {
            Vec::new()
        }
        fn restore(values: Vec<f64>, _extra: &[u8], _initialized: bool) -> Result<Self, String> {
            Ok(Panicky { values, time: 0.0 })
        }
    }

    #[test]
    fn a_panic_inside_a_call_becomes_fmi2error_on_that_instance_only() {
        let sink = LogSink::fmi2(None, std::ptr::null_mut());
        let new = |name| {
            let mut i = Instance::<Panicky>::new(name, sink, false);
            i.state = State::StepComplete;
            Box::into_raw(Box::new(i)) as fmi2Component
        };
        let (a, b) = (new("a"), new("b"));
        let status = fmi2DoStep::<Panicky>(a, 0.0, 0.1, 0);
        assert_eq!(status, Status::Error as c_int);
        unsafe {
            assert_eq!((*(a as *mut Instance<Panicky>)).state, State::Error);
            assert_eq!((*(b as *mut Instance<Panicky>)).state, State::StepComplete);
            // after an error, reset brings it back
            assert_eq!(fmi2Reset::<Panicky>(a), Status::Ok as c_int);
            assert_eq!((*(a as *mut Instance<Panicky>)).state, State::Instantiated);
            fmi2FreeInstance::<Panicky>(a);
            fmi2FreeInstance::<Panicky>(b);
        }
    }
}
