//! A minimal FMI 2.0 Co-Simulation host for Rust: load a built FMU library through its C ABI
//! (as any importer would) and drive it. Used by the tests and benchmarks; usable to run the
//! FMU from Rust.
//!
//! The logger handed to the FMU is a Rust `extern "C"` function with the fixed arguments
//! `(env, name, status, category, "%s", message)`, which is how this FMU always calls it;
//! declaring it C-variadic is not possible in stable Rust, and on x86-64 and AArch64 Linux the
//! two calling conventions agree for these pointer arguments.

use crate::abi::{fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2ValueReference};
use crate::instance::Logger;
use libloading::Library;
use std::ffi::{CStr, CString, c_char, c_double, c_int, c_void};
use std::path::Path;
use std::sync::Mutex;

type Instantiate = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const fmi2CallbackFunctions,
    c_int,
    c_int,
) -> fmi2Component;
type Free = unsafe extern "C" fn(fmi2Component);
type Setup =
    unsafe extern "C" fn(fmi2Component, c_int, c_double, c_double, c_int, c_double) -> c_int;
type Simple = unsafe extern "C" fn(fmi2Component) -> c_int;
type GetReal =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut c_double) -> c_int;
type SetReal =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const c_double) -> c_int;
type GetInteger =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut c_int) -> c_int;
type SetInteger =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const c_int) -> c_int;
type DoStep = unsafe extern "C" fn(fmi2Component, c_double, c_double, c_int) -> c_int;
type GetState = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> c_int;
type SetState = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> c_int;
type StateSize = unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> c_int;
type Serialize = unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut c_char, usize) -> c_int;
type Deserialize =
    unsafe extern "C" fn(fmi2Component, *const c_char, usize, *mut fmi2FMUstate) -> c_int;
type RealStatus = unsafe extern "C" fn(fmi2Component, c_int, *mut c_double) -> c_int;
type BoolStatus = unsafe extern "C" fn(fmi2Component, c_int, *mut c_int) -> c_int;

/// The FMU library's functions (all 34 are looked up, as importers do).
pub struct FmiLibrary {
    _lib: Library,
    pub instantiate: Instantiate,
    pub free_instance: Free,
    pub setup_experiment: Setup,
    pub enter_initialization_mode: Simple,
    pub exit_initialization_mode: Simple,
    pub terminate: Simple,
    pub reset: Simple,
    pub get_real: GetReal,
    pub set_real: SetReal,
    pub get_integer: GetInteger,
    pub set_integer: SetInteger,
    pub do_step: DoStep,
    pub get_fmu_state: GetState,
    pub set_fmu_state: SetState,
    pub free_fmu_state: GetState,
    pub serialized_size: StateSize,
    pub serialize: Serialize,
    pub deserialize: Deserialize,
    pub get_real_status: RealStatus,
    pub get_boolean_status: BoolStatus,
}

/// Every function an FMI 2.0 CS FMU must export.
pub const FMI2_CS_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

impl FmiLibrary {
    /// Load the library and look up all 34 functions.
    pub fn load(path: &Path) -> Result<Self, String> {
        // SAFETY: loading our own FMU library; its initialisers do nothing unusual.
        let lib = unsafe { Library::new(path) }
            .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        for name in FMI2_CS_FUNCTIONS {
            unsafe { lib.get::<*const c_void>(name.as_bytes()) }
                .map_err(|e| format!("{} lacks {name}: {e}", path.display()))?;
        }
        macro_rules! f {
            ($name:literal) => {
                // SAFETY: the symbol exists (checked above) and has the FMI 2 signature.
                *unsafe { lib.get($name.as_bytes()) }.map_err(|e| format!("{}: {e}", $name))?
            };
        }
        Ok(FmiLibrary {
            instantiate: f!("fmi2Instantiate"),
            free_instance: f!("fmi2FreeInstance"),
            setup_experiment: f!("fmi2SetupExperiment"),
            enter_initialization_mode: f!("fmi2EnterInitializationMode"),
            exit_initialization_mode: f!("fmi2ExitInitializationMode"),
            terminate: f!("fmi2Terminate"),
            reset: f!("fmi2Reset"),
            get_real: f!("fmi2GetReal"),
            set_real: f!("fmi2SetReal"),
            get_integer: f!("fmi2GetInteger"),
            set_integer: f!("fmi2SetInteger"),
            do_step: f!("fmi2DoStep"),
            get_fmu_state: f!("fmi2GetFMUstate"),
            set_fmu_state: f!("fmi2SetFMUstate"),
            free_fmu_state: f!("fmi2FreeFMUstate"),
            serialized_size: f!("fmi2SerializedFMUstateSize"),
            serialize: f!("fmi2SerializeFMUstate"),
            deserialize: f!("fmi2DeSerializeFMUstate"),
            get_real_status: f!("fmi2GetRealStatus"),
            get_boolean_status: f!("fmi2GetBooleanStatus"),
            _lib: lib,
        })
    }
}

/// Log lines an instance sent: `(status, category, message)`.
pub type LogLines = Mutex<Vec<(i32, String, String)>>;

unsafe extern "C" fn collect(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    _fmt: *const c_char,
    msg: *const c_char,
) {
    // SAFETY: env is the LogLines the host registered; strings are NUL-terminated.
    let lines = unsafe { &*(env as *const LogLines) };
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    if let Ok(mut l) = lines.lock() {
        l.push((status, text(category), text(msg)));
    }
}

/// One instance of the FMU, with its log.
pub struct HostInstance<'a> {
    pub lib: &'a FmiLibrary,
    pub c: fmi2Component,
    pub log: Box<LogLines>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl<'a> HostInstance<'a> {
    /// `fmi2Instantiate` as Co-Simulation, with a logger that collects into `self.log`.
    pub fn new(
        lib: &'a FmiLibrary,
        name: &str,
        guid: &str,
        logging_on: bool,
    ) -> Result<Self, String> {
        let log: Box<LogLines> = Box::new(Mutex::new(Vec::new()));
        // SAFETY: see the module doc on the logger's calling convention.
        let logger: Logger = unsafe {
            std::mem::transmute::<unsafe extern "C" fn(_, _, _, _, _, _), Logger>(collect)
        };
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(logger),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &*log as *const LogLines as *mut c_void,
        });
        let (n, g) = (CString::new(name).unwrap(), CString::new(guid).unwrap());
        let res = c"file:///tmp/qsls-fmu/resources";
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            (lib.instantiate)(
                n.as_ptr(),
                1,
                g.as_ptr(),
                res.as_ptr(),
                &*callbacks,
                0,
                logging_on as c_int,
            )
        };
        if c.is_null() {
            let lines = log
                .lock()
                .map(|l| l.iter().map(|x| x.2.clone()).collect::<Vec<_>>().join("; "))
                .unwrap_or_default();
            return Err(format!("fmi2Instantiate failed: {lines}"));
        }
        Ok(HostInstance {
            lib,
            c,
            log,
            _callbacks: callbacks,
        })
    }

    /// setupExperiment(t0), enter and exit initialisation, with parameters set in between.
    pub fn initialize(&self, t0: f64, reals: &[(u32, f64)], integers: &[(u32, i32)]) -> c_int {
        unsafe {
            let mut s = (self.lib.setup_experiment)(self.c, 0, 0.0, t0, 0, 0.0);
            s = s.max((self.lib.enter_initialization_mode)(self.c));
            for &(vr, v) in reals {
                s = s.max(self.set_real(&[vr], &[v]));
            }
            for &(vr, v) in integers {
                s = s.max((self.lib.set_integer)(self.c, &vr, 1, &v));
            }
            s.max((self.lib.exit_initialization_mode)(self.c))
        }
    }

    pub fn set_real(&self, vr: &[u32], v: &[f64]) -> c_int {
        assert_eq!(vr.len(), v.len());
        unsafe { (self.lib.set_real)(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }

    pub fn get_real(&self, vr: &[u32], out: &mut [f64]) -> c_int {
        assert_eq!(vr.len(), out.len());
        unsafe { (self.lib.get_real)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) }
    }

    pub fn do_step(&self, t: f64, h: f64) -> c_int {
        unsafe { (self.lib.do_step)(self.c, t, h, 1) }
    }

    /// The instance's state, serialised (get, size, serialise, free), or the failing status.
    pub fn serialize_state(&self) -> Result<Vec<u8>, c_int> {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        let mut size = 0;
        // SAFETY: the FMU's own state handle, freed before returning.
        unsafe {
            let s = (self.lib.get_fmu_state)(self.c, &mut st);
            if s != 0 {
                return Err(s);
            }
            let s = (self.lib.serialized_size)(self.c, st, &mut size);
            let mut bytes = vec![0 as c_char; size];
            let s = s.max((self.lib.serialize)(self.c, st, bytes.as_mut_ptr(), size));
            (self.lib.free_fmu_state)(self.c, &mut st);
            if s != 0 {
                return Err(s);
            }
            Ok(bytes.into_iter().map(|b| b as u8).collect())
        }
    }

    /// Deserialise `bytes` and set the instance to that state; the worst status.
    pub fn deserialize_state(&self, bytes: &[u8]) -> c_int {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: `bytes` outlives the call; the state handle is freed before returning.
        unsafe {
            let s = (self.lib.deserialize)(
                self.c,
                bytes.as_ptr() as *const c_char,
                bytes.len(),
                &mut st,
            );
            if s != 0 {
                return s;
            }
            let s = (self.lib.set_fmu_state)(self.c, st);
            s.max((self.lib.free_fmu_state)(self.c, &mut st))
        }
    }

    /// The callbacks this instance was made with (for instantiating more with the same log).
    pub fn _callbacks_ptr(&self) -> *const fmi2CallbackFunctions {
        &*self._callbacks
    }

    /// The messages logged so far, joined.
    pub fn log_text(&self) -> String {
        self.log
            .lock()
            .map(|l| {
                l.iter()
                    .map(|x| format!("[{}] {}", x.1, x.2))
                    .collect::<Vec<_>>()
                    .join("\n")
            })
            .unwrap_or_default()
    }
}

impl Drop for HostInstance<'_> {
    fn drop(&mut self) {
        // SAFETY: made by fmi2Instantiate and freed once.
        unsafe { (self.lib.free_instance)(self.c) };
    }
}
