//! FMI variables as data: one table per model, from which the model's value references and
//! `modelDescription.xml` are both generated. Generic over `B`, what a model binds a variable to
//! (the controller FMU binds its parameters into a `LawSpec`).

use controller::Choice;
use controller::fields::{Bound, Field};

/// FMI 2 causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

/// FMI 2 variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Set before initialisation only.
    Fixed,
    /// May be set between steps.
    Tunable,
    /// Changes continuously (inputs from the plant).
    Continuous,
    /// Changes only at control samples (the outputs).
    Discrete,
}

/// The FMI accessor a variable is read and written with (`fmi2GetReal`, `fmi2GetInteger`).
/// Enumerations are accessed as Integers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
}

/// An FMI `<Enumeration>` type generated from a [`Choice`]: items in `ALL` order, values 0, 1, ...
#[derive(Clone, Debug)]
pub struct EnumType {
    /// The `SimpleType` name (`LawKind`).
    pub name: &'static str,
    /// `(name, description)` of each item; the value is the position.
    pub items: Vec<(&'static str, &'static str)>,
    /// Decode with the enum's `TryFrom<i64>`: an error for a value that is no item.
    pub decode: fn(i64) -> Result<(), String>,
}

fn decode_as<T: Choice>(v: i64) -> Result<(), String> {
    T::from_value(v).map(|_| ())
}

/// The enumeration type of `T`.
pub fn enum_type<T: Choice>(name: &'static str) -> EnumType {
    EnumType {
        name,
        items: T::ALL.iter().map(|c| (c.name(), c.help())).collect(),
        decode: decode_as::<T>,
    }
}

/// One variable.
#[derive(Clone)]
pub struct Variable<B> {
    pub name: String,
    pub kind: Kind,
    /// The `<Enumeration>` type (an index into [`Variables::types`]), for enumerations.
    pub enumeration: Option<usize>,
    pub causality: Causality,
    pub variability: Variability,
    /// Unit name from [`UNITS`] ("" for none).
    pub unit: &'static str,
    pub start: f64,
    /// Declared in the XML (finite ends) and enforced on set.
    pub bound: Bound,
    pub description: String,
    /// What the model binds the variable to (e.g. a field of its parameters).
    pub bind: Option<B>,
}

/// Units and their SI base-unit exponents `(kg, m, s, rad)`.
pub const UNITS: &[(&str, [i32; 4])] = &[
    ("m", [0, 1, 0, 0]),
    ("m/s", [0, 1, -1, 0]),
    ("m/s2", [0, 1, -2, 0]),
    ("m/s3", [0, 1, -3, 0]),
    ("m/s4", [0, 1, -4, 0]),
    ("m/s5", [0, 1, -5, 0]),
    ("kg", [1, 0, 0, 0]),
    ("kg.m2", [1, 2, 0, 0]),
    ("kg/m", [1, -1, 0, 0]),
    ("s", [0, 0, 1, 0]),
    ("1/s", [0, 0, -1, 0]),
    ("N", [1, 1, -2, 0]),
    ("N/m", [1, 0, -2, 0]),
    ("N.s/m", [1, 0, -1, 0]),
    ("N.s", [1, 1, -1, 0]),
    ("Hz", [0, 0, -1, 0]),
    ("rad", [0, 0, 0, 1]),
    ("rad/s", [0, 0, -1, 1]),
    ("rad/s2", [0, 0, -2, 1]),
];

/// A model's table and its enumeration types.
#[derive(Clone)]
pub struct Variables<B> {
    pub list: Vec<Variable<B>>,
    pub types: Vec<EnumType>,
}

impl<B> std::fmt::Debug for Variables<B> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Variables({} variables)", self.list.len())
    }
}

impl<B> Variables<B> {
    /// The value reference of the variable called `name`.
    pub fn vr(&self, name: &str) -> Option<usize> {
        self.list.iter().position(|v| v.name == name)
    }
}

/// A model's table with the named value references its model reads and writes (`I`, one struct
/// per model); derefs to the table.
#[derive(Clone)]
pub struct Indexed<B, I> {
    pub table: Variables<B>,
    pub index: I,
}

impl<B, I> std::fmt::Debug for Indexed<B, I> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.table.fmt(f)
    }
}

impl<B, I> std::ops::Deref for Indexed<B, I> {
    type Target = Variables<B>;
    fn deref(&self) -> &Variables<B> {
        &self.table
    }
}

/// Builds a table in value-reference order.
pub struct Builder<B> {
    pub list: Vec<Variable<B>>,
    pub types: Vec<EnumType>,
}

impl<B: Copy> Default for Builder<B> {
    fn default() -> Self {
        Builder {
            list: Vec::new(),
            types: Vec::new(),
        }
    }
}

impl<B: Copy> Builder<B> {
    pub fn push(&mut self, v: Variable<B>) -> usize {
        self.list.push(v);
        self.list.len() - 1
    }
    /// A Real.
    #[allow(clippy::too_many_arguments)]
    pub fn real(
        &mut self,
        name: &str,
        c: Causality,
        v: Variability,
        unit: &'static str,
        start: f64,
        bound: Bound,
        desc: &str,
    ) -> usize {
        self.push(Variable {
            name: name.into(),
            kind: Kind::Real,
            enumeration: None,
            causality: c,
            variability: v,
            unit,
            start,
            bound,
            description: desc.into(),
            bind: None,
        })
    }
    /// A D-vector `name[1..D]` of Reals.
    pub fn vec<const D: usize>(
        &mut self,
        name: &str,
        c: Causality,
        v: Variability,
        unit: &'static str,
        start: [f64; D],
        desc: &str,
    ) -> [usize; D] {
        std::array::from_fn(|i| {
            self.real(
                &format!("{name}[{}]", i + 1),
                c,
                v,
                unit,
                start[i],
                Bound::FINITE,
                &format!("{desc}, component {}", i + 1),
            )
        })
    }
    /// A parameter from a [`Field`] of a parameter struct: `prefix.name`, its unit, range and
    /// description, its start value the struct's `Default`.
    pub fn field<T: Default>(
        &mut self,
        prefix: &str,
        f: &'static Field<T>,
        v: Variability,
        bind: B,
    ) -> usize {
        let i = self.real(
            &format!("{prefix}.{}", f.name),
            Causality::Parameter,
            v,
            f.unit,
            f.default_value(),
            f.bound,
            f.doc,
        );
        self.list[i].bind = Some(bind);
        i
    }
    /// A Fixed enumeration parameter of type `T`, starting at `start`.
    pub fn choice<T: Choice>(
        &mut self,
        name: &str,
        type_name: &'static str,
        start: T,
        desc: &str,
        bind: Option<B>,
    ) -> usize {
        let t = match self.types.iter().position(|t| t.name == type_name) {
            Some(t) => t,
            None => {
                self.types.push(enum_type::<T>(type_name));
                self.types.len() - 1
            }
        };
        self.push(Variable {
            name: name.into(),
            kind: Kind::Integer,
            enumeration: Some(t),
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: "",
            start: start.value() as f64,
            bound: Bound::non_negative((T::ALL.len() - 1) as f64),
            description: format!("{desc}: {}", T::listing()),
            bind,
        })
    }
    pub fn finish(self) -> Variables<B> {
        Variables {
            list: self.list,
            types: self.types,
        }
    }
}

impl<B> Variable<B> {
    /// Whether `v` is an acceptable value, or why not (naming the variable).
    pub fn check(&self, v: f64, types: &[EnumType]) -> Result<(), String> {
        if let Some(t) = self.enumeration {
            return (types[t].decode)(v as i64).map_err(|e| format!("{} = {e}", self.name));
        }
        if !v.is_finite() {
            return Err(format!("{} = {v} is not finite", self.name));
        }
        self.bound.check(&self.name, self.unit, v)
    }
}
