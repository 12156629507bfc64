//! Parameters as data: each real parameter of a parameter struct is a [`Field`] with its name,
//! unit, admissible range and documentation, in one table per struct (`ModelParams::FIELDS`,
//! ...). The same table validates the struct (one helper, [`check_fields`]) and generates the
//! FMU's variables, their start values (from `Default`) and their declared ranges.

/// The admissible range of a real parameter: `min ≤ v ≤ max`, or `min < v` when
/// `min_exclusive`. Infinite ends are open; a value must always be finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bound {
    pub min: f64,
    pub min_exclusive: bool,
    pub max: f64,
}

impl Bound {
    /// Any finite value.
    pub const FINITE: Bound = Bound {
        min: f64::NEG_INFINITY,
        min_exclusive: false,
        max: f64::INFINITY,
    };
    /// `0 < v ≤ max`: masses, lengths, bandwidths that must not vanish.
    pub const fn positive(max: f64) -> Bound {
        Bound {
            min: 0.0,
            min_exclusive: true,
            max,
        }
    }
    /// `0 ≤ v ≤ max`: gains (0 turns a term off).
    pub const fn non_negative(max: f64) -> Bound {
        Bound {
            min: 0.0,
            min_exclusive: false,
            max,
        }
    }

    /// `-max ≤ v ≤ max`: positions, velocities, angles.
    pub const fn symmetric(max: f64) -> Bound {
        Bound {
            min: -max,
            min_exclusive: false,
            max,
        }
    }

    /// Whether `v` is admissible.
    pub fn admits(&self, v: f64) -> bool {
        v.is_finite() && (v > self.min || (!self.min_exclusive && v == self.min)) && v <= self.max
    }

    /// The range in interval notation, `(0, 100]`, `[1e-6, 1]`.
    pub fn interval(&self) -> String {
        let lo = if self.min.is_finite() {
            format!(
                "{}{}",
                if self.min_exclusive { "(" } else { "[" },
                number(self.min)
            )
        } else {
            "(-inf".to_string()
        };
        let hi = if self.max.is_finite() {
            format!("{}]", number(self.max))
        } else {
            "inf)".to_string()
        };
        format!("{lo}, {hi}")
    }

    /// An error naming `name`, the value and the admissible range, unless `v` is admissible.
    pub fn check(&self, name: &str, unit: &str, v: f64) -> Result<(), String> {
        if self.admits(v) {
            return Ok(());
        }
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        Err(format!(
            "{name} = {} is outside its admissible range {}{unit}",
            number(v),
            self.interval()
        ))
    }
}

/// `v` as a message shows it: `0.6`, `10000`; very large and very small magnitudes in
/// exponent form (`1e308`, `1e-6`), not as 300 digits.
pub fn number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// One real parameter of the struct `T`.
pub struct Field<T> {
    /// The serde field name (`m_q`); also the last part of the FMU variable's name.
    pub name: &'static str,
    /// SI unit as the FMU declares it (`kg`, `1/s`, `m/s2`; "" for none).
    pub unit: &'static str,
    pub bound: Bound,
    /// One line: what it is, where the paper has it.
    pub doc: &'static str,
    pub get: fn(&T) -> f64,
    pub set: fn(&mut T, f64),
}

impl<T> Field<T> {
    /// This field's value in `T::default()`: its documented default.
    pub fn default_value(&self) -> f64
    where
        T: Default,
    {
        (self.get)(&T::default())
    }
}

/// A [`Field`] of `$t` named after its struct field: `field!(ModelParams, m_q, "kg",
/// Bound::positive(1e3), "...")`.
#[macro_export]
macro_rules! field {
    ($t:ty, $f:ident, $unit:expr, $bound:expr, $doc:expr) => {
        $crate::fields::Field::<$t> {
            name: stringify!($f),
            unit: $unit,
            bound: $bound,
            doc: $doc,
            get: |p: &$t| p.$f,
            set: |p: &mut $t, v: f64| p.$f = v,
        }
    };
}

/// The one validation helper: an error naming the first field of `p` outside its range
/// (prefixed `prefix`, e.g. `gain `), with the admissible range.
pub fn check_fields<T>(prefix: &str, fields: &[Field<T>], p: &T) -> Result<(), String> {
    for f in fields {
        f.bound
            .check(&format!("{prefix}{}", f.name), f.unit, (f.get)(p))?;
    }
    Ok(())
}
