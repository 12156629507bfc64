//! Serialised FMU state: a versioned little-endian byte format.
//!
//! ```text
//! "QSLSFMU\0"  magic (8 bytes)
//! u32          format version (of this framing)
//! u32 + bytes  GUID of the model that wrote it
//! u8           state (0 instantiated, 1 initialization mode, 2 step complete, 3 step failed, 4 terminated, 5 error)
//! u8           status of the last doStep (0 ok, 2 discard)
//! f64          last successful time
//! u32 + f64s   every variable's value, by value reference
//! u32 + bytes  the model's own state (`FmuModel::save_extra`: for the controller its clock and
//!              the controller's `save_state`, for the plant its physics state)
//! ```

use crate::instance::{Snapshot, Standard, State, Status};
use crate::model::FmuModel;
use controller::state::StateReader;

const MAGIC: &[u8; 8] = b"QSLSFMU\0";
/// The FMI 3 FMUs' states: the same framing under their own magic and instantiation token.
const MAGIC3: &[u8; 8] = b"QSLSFMI3";

fn magic(standard: Standard) -> &'static [u8; 8] {
    match standard {
        Standard::Fmi2 => MAGIC,
        Standard::Fmi3 => MAGIC3,
    }
}

/// The model's identity in a state: its FMI 2 GUID or its FMI 3 instantiation token.
fn identity<M: FmuModel>(standard: Standard) -> &'static str {
    match standard {
        Standard::Fmi2 => M::guid(),
        Standard::Fmi3 => M::token3(),
    }
}
/// 7: the UDE law's state format 5 (the velocity observer's noise estimate); 6: format 4.
/// 5: the model's clock moved into its own bytes (4 kept `t0`, `time` and the sample index
/// here; 3 serialised the UDE law's filters field by field).
const VERSION: u32 = 7;

fn state_code(s: State) -> u8 {
    match s {
        State::Instantiated => 0,
        State::InitializationMode => 1,
        State::StepComplete => 2,
        State::StepFailed => 3,
        State::Terminated => 4,
        State::Error => 5,
    }
}

fn state_from(c: u8) -> Option<State> {
    Some(match c {
        0 => State::Instantiated,
        1 => State::InitializationMode,
        2 => State::StepComplete,
        3 => State::StepFailed,
        4 => State::Terminated,
        5 => State::Error,
        _ => return None,
    })
}

/// The bytes of a snapshot (of an FMI 2 instance).
pub fn serialize<M: FmuModel>(s: &Snapshot<M>) -> Vec<u8> {
    serialize_as(Standard::Fmi2, s)
}

/// The bytes of a snapshot of an instance of `standard`.
pub fn serialize_as<M: FmuModel>(standard: Standard, s: &Snapshot<M>) -> Vec<u8> {
    let mut b = Vec::new();
    b.extend_from_slice(magic(standard));
    b.extend_from_slice(&VERSION.to_le_bytes());
    let g = identity::<M>(standard);
    b.extend_from_slice(&(g.len() as u32).to_le_bytes());
    b.extend_from_slice(g.as_bytes());
    b.push(state_code(s.state));
    b.push(s.last_step as u8);
    b.extend_from_slice(&s.last_successful_time.to_le_bytes());
    let values = s.model.values();
    b.extend_from_slice(&(values.len() as u32).to_le_bytes());
    for x in values {
        b.extend_from_slice(&x.to_le_bytes());
    }
    let extra = s.model.save_extra();
    b.extend_from_slice(&(extra.len() as u32).to_le_bytes());
    b.extend_from_slice(&extra);
    b
}

/// A snapshot from bytes, or why they are not one of ours (an FMI 2 instance's).
pub fn deserialize<M: FmuModel>(bytes: &[u8]) -> Result<Snapshot<M>, String> {
    deserialize_as(Standard::Fmi2, bytes)
}

/// A snapshot from bytes for an instance of `standard`, or why they are not one of its.
pub fn deserialize_as<M: FmuModel>(
    standard: Standard,
    bytes: &[u8],
) -> Result<Snapshot<M>, String> {
    let mut r = StateReader::raw(bytes);
    let m = r.take(8)?;
    if m != magic(standard) {
        return Err(match (standard, m == MAGIC, m == MAGIC3) {
            (Standard::Fmi3, true, _) => {
                "a state of the FMI 2.0 FMU: this FMI 3.0 FMU reads only its own states".into()
            }
            (Standard::Fmi2, _, true) => {
                "a state of the FMI 3.0 FMU: this FMI 2.0 FMU reads only its own states".into()
            }
            _ => "not a qsls FMU state (bad magic)".into(),
        });
    }
    let version = r.u32()?;
    if version != VERSION {
        return Err(format!(
            "state format version {version} was written by another release of this FMU; this one reads only version {VERSION} (re-create the state with this FMU)"
        ));
    }
    let n = r.u32()? as usize;
    let g = String::from_utf8_lossy(r.take(n)?).to_string();
    if g != identity::<M>(standard) {
        return Err(format!("state was written by a different model (GUID {g})"));
    }
    let state = state_from(r.u8()?).ok_or("bad state code")?;
    let last_step = match r.u8()? {
        0 => Status::Ok,
        2 => Status::Discard,
        c => return Err(format!("bad step status code {c}")),
    };
    let last_successful_time = r.f64()?;
    let count = r.u32()? as usize;
    let expected = M::variables().list.len();
    if count != expected {
        return Err(format!("state has {count} variables, the model {expected}"));
    }
    let values = (0..count)
        .map(|_| r.f64())
        .collect::<Result<Vec<f64>, String>>()?;
    let n = r.u32()? as usize;
    let extra = r.take(n)?;
    r.finish()?;
    let initialized = !matches!(state, State::Instantiated | State::InitializationMode);
    let model = M::restore(values, extra, initialized)?;
    Ok(Snapshot {
        state,
        model,
        last_step,
        last_successful_time,
    })
}
