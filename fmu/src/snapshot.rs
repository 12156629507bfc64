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
//! u8 + f64×37  UDE filters present, then t, Δ̂_L, Δ̂_C, y_L, y_C, a_L, a_C, c_L, c_C, a_X, a_Y,
//!              and the rates of a_X, a_Y
//! u8 + f64×19  numerical differentiator present (options.derivatives = 2), then t, the last
//! + u8×3       samples of F_xd, ω_d, r_d, their filtered rates, and the valid samples seen of each
//! ```

use crate::description::guid;
use crate::instance::{Snapshot, State, Status};
use crate::model::Model;
use controller::ude::{NumericalDerivatives, UdeFilters};
use nalgebra::Vector3;

const MAGIC: &[u8; 8] = b"QSLSFMU\0";
/// 3: the disturbance-aware model's filters (c_L, c_C, a_X, a_Y and their rates) joined the UDE
/// filters, and the differentiator counts its valid samples.
const VERSION: u32 = 3;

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
    match s.model.controller.filters() {
        None => b.push(0),
        Some(f) => {
            b.push(1);
            b.extend_from_slice(&f.t.to_le_bytes());
            for v in [
                f.delta_l, f.delta_c, f.y_l, f.y_c, f.a_l, f.a_c, f.c_l, f.c_c, f.a_x, f.a_y,
                f.a_x_rate, f.a_y_rate,
            ] {
                for x in v.iter() {
                    b.extend_from_slice(&x.to_le_bytes());
                }
            }
        }
    }
    match s.model.controller.numerical() {
        None => b.push(0),
        Some(n) => {
            b.push(1);
            b.extend_from_slice(&n.t.to_le_bytes());
            for v in n.values.iter().chain(n.rates.iter()) {
                for x in v.iter() {
                    b.extend_from_slice(&x.to_le_bytes());
                }
            }
            b.extend_from_slice(&n.seen);
        }
    }
    b
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.b.len());
        let end = end.ok_or_else(|| {
            format!(
                "state is truncated: needs {n} more bytes at offset {}",
                self.at
            )
        })?;
        let s = &self.b[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().unwrap()))
    }
    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
    fn v3(&mut self) -> Result<Vector3<f64>, String> {
        Ok(Vector3::new(self.f64()?, self.f64()?, self.f64()?))
    }
}

/// A snapshot from bytes, or why they are not one of ours.
pub fn deserialize(bytes: &[u8]) -> Result<Snapshot, String> {
    let mut r = Reader { b: bytes, at: 0 };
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
    let filters = match r.u8()? {
        0 => None,
        1 => Some(UdeFilters {
            t: r.f64()?,
            delta_l: r.v3()?,
            delta_c: r.v3()?,
            y_l: r.v3()?,
            y_c: r.v3()?,
            a_l: r.v3()?,
            a_c: r.v3()?,
            c_l: r.v3()?,
            c_c: r.v3()?,
            a_x: r.v3()?,
            a_y: r.v3()?,
            a_x_rate: r.v3()?,
            a_y_rate: r.v3()?,
        }),
        c => return Err(format!("bad filter flag {c}")),
    };
    let numerical = match r.u8()? {
        0 => None,
        1 => Some(NumericalDerivatives {
            t: r.f64()?,
            values: [r.v3()?, r.v3()?, r.v3()?],
            rates: [r.v3()?, r.v3()?, r.v3()?],
            seen: [r.u8()?, r.u8()?, r.u8()?],
        }),
        c => return Err(format!("bad differentiator flag {c}")),
    };
    if r.at != bytes.len() {
        return Err(format!(
            "{} trailing bytes after the state",
            bytes.len() - r.at
        ));
    }
    model.t0 = t0;
    model.time = time;
    model.next_sample = next_sample;
    let initialized = !matches!(state, State::Instantiated | State::InitializationMode);
    model.rebuild(initialized, filters, numerical);
    Ok(Snapshot {
        state,
        model,
        last_step,
        last_successful_time,
    })
}
