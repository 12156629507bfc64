//! Serialised FMU state: a versioned little-endian byte format.
//!
//! ```text
//! "QSLSFMU\0"  magic (8 bytes)
//! u32          format version (1)
//! u32 + bytes  GUID of the model that wrote it
//! u8           state (0 instantiated, 1 initialization mode, 2 step complete, 3 step failed, 4 terminated, 5 error)
//! u8           status of the last doStep (0 ok, 2 discard)
//! f64 × 3      last successful time, t0, time
//! u64          index of the next control sample
//! u32 + f64s   every variable's value, by value reference
//! u32 + bytes  the controller's own saved state (`Controller::save_state`: a header naming the
//!              law and its format version, then what that law carries between updates)
//! ```

use crate::description::guid;
use crate::instance::{Snapshot, State, Status};
use crate::model::Model;
use controller::state::StateReader;

const MAGIC: &[u8; 8] = b"QSLSFMU\0";
/// 4: the controller's state is its own opaque `save_state` (3 serialised the UDE law's filters
/// here, field by field).
const VERSION: u32 = 4;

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

/// The bytes of a snapshot.
pub fn serialize(s: &Snapshot) -> Vec<u8> {
    let mut b = Vec::new();
    b.extend_from_slice(MAGIC);
    b.extend_from_slice(&VERSION.to_le_bytes());
    let g = guid();
    b.extend_from_slice(&(g.len() as u32).to_le_bytes());
    b.extend_from_slice(g.as_bytes());
    b.push(state_code(s.state));
    b.push(s.last_step as u8);
    for x in [s.last_successful_time, s.model.t0, s.model.time] {
        b.extend_from_slice(&x.to_le_bytes());
    }
    b.extend_from_slice(&s.model.next_sample.to_le_bytes());
    b.extend_from_slice(&(s.model.values.len() as u32).to_le_bytes());
    for x in &s.model.values {
        b.extend_from_slice(&x.to_le_bytes());
    }
    let law = s.model.controller.save_state();
    b.extend_from_slice(&(law.len() as u32).to_le_bytes());
    b.extend_from_slice(&law);
    b
}

/// A snapshot from bytes, or why they are not one of ours.
pub fn deserialize(bytes: &[u8]) -> Result<Snapshot, String> {
    let mut r = StateReader::raw(bytes);
    if r.take(8)? != MAGIC {
        return Err("not a qsls FMU state (bad magic)".into());
    }
    let version = r.u32()?;
    if version != VERSION {
        return Err(format!(
            "state format version {version} was written by another release of this FMU; this one reads only version {VERSION} (re-create the state with this FMU)"
        ));
    }
    let n = r.u32()? as usize;
    let g = String::from_utf8_lossy(r.take(n)?).to_string();
    if g != guid() {
        return Err(format!("state was written by a different model (GUID {g})"));
    }
    let state = state_from(r.u8()?).ok_or("bad state code")?;
    let last_step = match r.u8()? {
        0 => Status::Ok,
        2 => Status::Discard,
        c => return Err(format!("bad step status code {c}")),
    };
    let (last_successful_time, t0, time) = (r.f64()?, r.f64()?, r.f64()?);
    let next_sample = r.u64()?;
    let mut model = Model::new();
    let count = r.u32()? as usize;
    if count != model.values.len() {
        return Err(format!(
            "state has {count} variables, the model {}",
            model.values.len()
        ));
    }
    for i in 0..count {
        model.values[i] = r.f64()?;
    }
    let n = r.u32()? as usize;
    let law = r.take(n)?;
    r.finish()?;
    model.t0 = t0;
    model.time = time;
    model.next_sample = next_sample;
    let initialized = !matches!(state, State::Instantiated | State::InitializationMode);
    model.rebuild(initialized, law)?;
    Ok(Snapshot {
        state,
        model,
        last_step,
        last_successful_time,
    })
}
