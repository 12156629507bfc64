//! One FMU instance: the model, the state machine of allowed calls, logging. Safe Rust; the
//! C ABI in `fmi2.rs` only converts pointers and calls into here.

use crate::description::LOG_CATEGORIES;
use crate::model::{FmuModel, Phase, check_set};
use crate::variables::Kind;
use std::ffi::{CString, c_char, c_int, c_void};

/// `fmi2Status`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

/// The FMI 2 Co-Simulation states (FMI 2.0.4, 4.2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    /// `fmi2DoStep` returned fmi2Discard.
    StepFailed,
    Terminated,
    /// A call returned fmi2Error: only get, `fmi2SetFMUstate`, `fmi2Reset`, `fmi2FreeInstance`.
    Error,
}

/// `fmi2CallbackLogger` (C-variadic: always called with `"%s"` and the message).
pub type Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

/// `fmi3LogMessageCallback`.
pub type Logger3 = unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char);

/// Which standard an instance was made by: its log callback, the function names its messages
/// give, its states' format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

/// Where log lines go.
#[derive(Clone, Copy, Debug)]
pub struct LogSink {
    /// The FMI 2 callback (`fmi2CallbackLogger`).
    pub logger: Option<Logger>,
    /// The FMI 3 callback (`fmi3LogMessageCallback`).
    pub logger3: Option<Logger3>,
    pub env: *mut c_void,
    pub standard: Standard,
}

impl LogSink {
    /// An FMI 2 instance's sink.
    pub fn fmi2(logger: Option<Logger>, env: *mut c_void) -> Self {
        LogSink {
            logger,
            logger3: None,
            env,
            standard: Standard::Fmi2,
        }
    }

    /// An FMI 3 instance's sink.
    pub fn fmi3(logger3: Option<Logger3>, env: *mut c_void) -> Self {
        LogSink {
            logger: None,
            logger3,
            env,
            standard: Standard::Fmi3,
        }
    }
}

/// Marks a live instance (checked before each use, cleared on free).
pub const MAGIC: u64 = 0x5153_4c53_464d_5532; // "QSLSFMU2"

/// One instance of the model `M`.
pub struct Instance<M: FmuModel> {
    pub magic: u64,
    pub name: String,
    pub name_c: CString,
    pub sink: LogSink,
    pub logging_on: bool,
    /// Enabled flag per entry of [`LOG_CATEGORIES`].
    pub categories: Vec<bool>,
    pub state: State,
    pub model: M,
    /// Status of the last `fmi2DoStep` and the time it reached.
    pub last_step: Status,
    pub last_successful_time: f64,
    /// The resource folder, if the location parsed (this FMU ships no resources).
    pub resources: Option<std::path::PathBuf>,
}

/// A saved FMU state (`fmi2FMUstate`).
#[derive(Clone)]
pub struct Snapshot<M: FmuModel> {
    pub state: State,
    pub model: M,
    pub last_step: Status,
    pub last_successful_time: f64,
}

/// Counted for [`crate::unload`]: the library's shared tables are freed at unload only when
/// no instance is alive.
impl<M: FmuModel> Drop for Instance<M> {
    fn drop(&mut self) {
        crate::unload::instance_ended();
    }
}

impl<M: FmuModel> Instance<M> {
    pub fn new(name: &str, sink: LogSink, logging_on: bool) -> Self {
        crate::unload::instance_made();
        Instance {
            magic: MAGIC,
            name: name.to_string(),
            name_c: CString::new(name.replace('\0', " ")).unwrap_or_default(),
            sink,
            logging_on,
            categories: vec![true; LOG_CATEGORIES.len()],
            state: State::Instantiated,
            model: M::new(),
            last_step: Status::Ok,
            last_successful_time: 0.0,
            resources: None,
        }
    }

    /// Pass a message to the host's logger (Discard and Error always; others if enabled).
    pub fn log(&self, status: Status, category: &str, message: &str) {
        if status < Status::Discard && !self.logging_on {
            return;
        }
        let enabled = LOG_CATEGORIES
            .iter()
            .position(|(c, _)| *c == category)
            .is_some_and(|i| self.categories[i]);
        if !(status >= Status::Discard || (self.logging_on && enabled)) {
            return;
        }
        emit(&self.sink, &self.name_c, status, category, message);
    }

    pub fn error(&self, message: &str) -> Status {
        self.log(Status::Error, "logStatusError", message);
        Status::Error
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        self.logging_on = on;
        if categories.is_empty() {
            self.categories.iter_mut().for_each(|c| *c = true);
            return Status::Ok;
        }
        self.categories.iter_mut().for_each(|c| *c = false);
        for cat in categories {
            match LOG_CATEGORIES.iter().position(|(c, _)| c == cat) {
                Some(i) => self.categories[i] = true,
                None => {
                    return self.error(&format!(
                        "fmi2SetDebugLogging: unknown log category '{cat}'"
                    ));
                }
            }
        }
        Status::Ok
    }

    fn phase(&self) -> Phase {
        match self.state {
            State::Instantiated | State::InitializationMode => Phase::Configuring,
            _ => Phase::Running,
        }
    }

    /// `fmi2SetReal` / `fmi2SetInteger`: all values are checked before any is written.
    pub fn set(&mut self, func: &str, kind: Kind, vrs: &[u32], values: &[f64]) -> Status {
        let phase = self.phase();
        for (&vr, &v) in vrs.iter().zip(values) {
            if let Err(e) = check_set(M::variables(), vr, kind, v, phase) {
                return self.error(&format!("{func}: {e}; nothing was set"));
            }
        }
        match self.model.apply_set(vrs, values) {
            Ok(()) => Status::Ok,
            Err(e) => self.error(&format!("{func}: {e}; nothing was set")),
        }
    }

    pub fn setup_experiment(&mut self, start_time: f64) -> Status {
        if !start_time.is_finite() {
            return self.error(&format!(
                "fmi2SetupExperiment: startTime {start_time} is not finite"
            ));
        }
        self.model.set_start_time(start_time);
        Status::Ok
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        let t0 = self.model.start_time();
        match self.model.initialize() {
            Ok(()) => {
                self.state = State::StepComplete;
                self.last_successful_time = t0;
                self.log(
                    Status::Ok,
                    "logEvents",
                    &format!("initialised at t = {t0} s"),
                );
                Status::Ok
            }
            Err(e) => self.error(&format!("fmi2ExitInitializationMode: {e}")),
        }
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        if !(h.is_finite() && h > 0.0) {
            return self.error(&format!(
                "fmi2DoStep: communicationStepSize must be positive and finite, got {h}"
            ));
        }
        let now = self.model.time();
        if !t.is_finite() || (t - now).abs() > 1e-9 * now.abs().max(1.0) {
            return self.error(&format!(
                "fmi2DoStep: currentCommunicationPoint {t} s does not match the FMU's time {now} s"
            ));
        }
        let (grid, period) = self.model.grid();
        let steps = h / period;
        if steps > crate::model::MAX_GRID_STEPS {
            return self.error(&format!(
                "fmi2DoStep: communicationStepSize {h} s needs {steps:e} steps of {grid} = {period} s; \
                 at most {:e} are taken in one fmi2DoStep (call it with a shorter step)",
                crate::model::MAX_GRID_STEPS
            ));
        }
        // snap to the FMU's own time so round-off in the master's clock does not accumulate
        match self.model.do_step(now, h) {
            Ok(()) => {
                self.last_step = Status::Ok;
                self.last_successful_time = self.model.time();
                Status::Ok
            }
            Err(f) => {
                self.last_step = Status::Discard;
                self.last_successful_time = f.reached;
                self.state = State::StepFailed;
                self.log(
                    Status::Discard,
                    "logStatusDiscard",
                    &format!("fmi2DoStep: {} (stopped at t = {} s)", f.message, f.reached),
                );
                Status::Discard
            }
        }
    }

    /// `fmi2Reset`: exactly the just-instantiated instance.
    pub fn reset(&mut self) -> Status {
        self.model = M::new();
        self.state = State::Instantiated;
        self.last_step = Status::Ok;
        self.last_successful_time = 0.0;
        self.log(Status::Ok, "logEvents", "reset");
        Status::Ok
    }

    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            state: self.state,
            model: self.model.clone(),
            last_step: self.last_step,
            last_successful_time: self.last_successful_time,
        }
    }

    pub fn restore(&mut self, s: &Snapshot<M>) {
        self.state = s.state;
        self.model = s.model.clone();
        self.last_step = s.last_step;
        self.last_successful_time = s.last_successful_time;
    }
}

/// Send one line to the logger, or to stderr when the host gave none.
pub fn emit(sink: &LogSink, name: &CString, status: Status, category: &str, message: &str) {
    // the shared code names the FMI 2 functions; an FMI 3 instance's log names its own
    let message = match sink.standard {
        Standard::Fmi2 => std::borrow::Cow::Borrowed(message),
        Standard::Fmi3 => std::borrow::Cow::Owned(message.replace("fmi2", "fmi3")),
    };
    let cat = CString::new(category).unwrap_or_default();
    let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
    match (sink.logger, sink.logger3) {
        (Some(logger), _) => {
            // SAFETY: the host gave this logger for this instance; all strings are NUL-terminated
            // and outlive the call; "%s" makes the variadic call take exactly one char*.
            unsafe {
                logger(
                    sink.env,
                    name.as_ptr(),
                    status as c_int,
                    cat.as_ptr(),
                    c"%s".as_ptr(),
                    msg.as_ptr(),
                )
            };
        }
        (None, Some(logger3)) => {
            // SAFETY: the host's fmi3LogMessageCallback; NUL-terminated strings that outlive it.
            unsafe { logger3(sink.env, status as c_int, cat.as_ptr(), msg.as_ptr()) };
        }
        (None, None) => eprintln!("[{}] {category}: {message}", name.to_string_lossy()),
    }
}

/// The folder named by `fmuResourceLocation` (`file:/p`, `file:///p`, `file://localhost/p`,
/// percent-encoded), or None if it is not a local file URI.
pub fn resource_path(uri: &str) -> Option<std::path::PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let path = if let Some(r) = rest.strip_prefix("//") {
        // authority: empty or localhost
        let slash = r.find('/')?;
        let (host, p) = r.split_at(slash);
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return None;
        }
        p
    } else {
        rest
    };
    if !path.starts_with('/') {
        return None;
    }
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Some(std::path::PathBuf::from(String::from_utf8(out).ok()?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_locations_parse_in_every_common_form() {
        let want = Some(std::path::PathBuf::from("/tmp/my fmu/resources"));
        assert_eq!(resource_path("file:///tmp/my%20fmu/resources"), want);
        assert_eq!(resource_path("file:/tmp/my%20fmu/resources"), want);
        assert_eq!(
            resource_path("file://localhost/tmp/my%20fmu/resources"),
            want
        );
        assert_eq!(resource_path("file:///tmp/my fmu/resources"), want);
        assert_eq!(resource_path("http://example.org/x"), None);
        assert_eq!(resource_path("file://otherhost/x"), None);
        assert_eq!(resource_path("file:///bad%2"), None);
        assert_eq!(resource_path("file:///bad%zz"), None);
    }
}
