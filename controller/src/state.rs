//! The byte format of a controller's saved state ([`crate::Controller::save_state`]): a header
//! naming the law and the format version, then little-endian numbers. Opaque to its users (the
//! FMU stores it as it is); each law reads back only what it wrote.

use nalgebra::{Matrix3, Vector3, Vector4};

/// Writes a saved state.
#[derive(Default)]
pub struct StateWriter {
    pub bytes: Vec<u8>,
}

impl StateWriter {
    /// A state of law `law` (its `name()`) in format `version`.
    pub fn new(law: &str, version: u32) -> Self {
        let mut w = StateWriter::default();
        w.u32(law.len() as u32);
        w.bytes.extend_from_slice(law.as_bytes());
        w.u32(version);
        w
    }
    pub fn u8(&mut self, v: u8) {
        self.bytes.push(v);
    }
    pub fn u32(&mut self, v: u32) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    pub fn u64(&mut self, v: u64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    pub fn f64(&mut self, v: f64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    pub fn v3(&mut self, v: &Vector3<f64>) {
        for x in v.iter() {
            self.f64(*x);
        }
    }
    pub fn v4(&mut self, v: &Vector4<f64>) {
        for x in v.iter() {
            self.f64(*x);
        }
    }
    /// Column-major.
    pub fn m3(&mut self, m: &Matrix3<f64>) {
        for x in m.iter() {
            self.f64(*x);
        }
    }
    /// An optional part stamped with its time: a presence flag, then `t` and the numbers.
    pub fn timed<X: AsRef<[f64]>>(&mut self, part: Option<(f64, X)>) {
        match part {
            None => self.u8(0),
            Some((t, x)) => {
                self.u8(1);
                self.f64(t);
                for &v in x.as_ref() {
                    self.f64(v);
                }
            }
        }
    }

    pub fn finish(self) -> Vec<u8> {
        self.bytes
    }
}

/// Reads a saved state; every error says what was wrong.
pub struct StateReader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> StateReader<'a> {
    /// Plain bytes (no header).
    pub fn raw(bytes: &'a [u8]) -> Self {
        StateReader { bytes, at: 0 }
    }

    /// A state that must have been written by law `law` in format `version`.
    pub fn new(bytes: &'a [u8], law: &str, version: u32) -> Result<Self, String> {
        let mut r = StateReader::raw(bytes);
        let n = r.u32()? as usize;
        let name = String::from_utf8_lossy(r.take(n)?).to_string();
        if name != law {
            return Err(format!(
                "the saved state is of the '{name}' law, not of '{law}'"
            ));
        }
        let v = r.u32()?;
        if v != version {
            return Err(format!(
                "the '{law}' state is in format version {v}; this build reads only version {version}"
            ));
        }
        Ok(r)
    }
    pub fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| {
            format!(
                "state is truncated: needs {n} more bytes at offset {}",
                self.at
            )
        })?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    /// What [`StateWriter::timed`] wrote for a part of `N` numbers (`what` names it in errors).
    pub fn timed<const N: usize>(&mut self, what: &str) -> Result<Option<(f64, [f64; N])>, String> {
        if !self.flag(what)? {
            return Ok(None);
        }
        let t = self.f64()?;
        let mut x = [0.0; N];
        for v in x.iter_mut() {
            *v = self.f64()?;
        }
        Ok(Some((t, x)))
    }

    pub fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    pub fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    pub fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    pub fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    pub fn v3(&mut self) -> Result<Vector3<f64>, String> {
        Ok(Vector3::new(self.f64()?, self.f64()?, self.f64()?))
    }
    pub fn v4(&mut self) -> Result<Vector4<f64>, String> {
        Ok(Vector4::new(
            self.f64()?,
            self.f64()?,
            self.f64()?,
            self.f64()?,
        ))
    }
    /// Column-major.
    pub fn m3(&mut self) -> Result<Matrix3<f64>, String> {
        let mut m = Matrix3::zeros();
        for x in m.iter_mut() {
            *x = self.f64()?;
        }
        Ok(m)
    }
    /// A presence flag: 0 absent, 1 present.
    pub fn flag(&mut self, what: &str) -> Result<bool, String> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            c => Err(format!("bad {what} flag {c}")),
        }
    }
    /// Bytes not read yet.
    pub fn remaining(&self) -> usize {
        self.bytes.len() - self.at
    }
    /// An error unless every byte was read.
    pub fn finish(self) -> Result<(), String> {
        match self.remaining() {
            0 => Ok(()),
            n => Err(format!("{n} trailing bytes after the state")),
        }
    }
}
