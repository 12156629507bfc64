//! The FMU's variables: one declarative table, from which both the Rust side (value references,
//! the [`Index`] the model reads through, the bindings into [`LawSpec`]) and
//! `modelDescription.xml` are generated.
//!
//! The law's parameters are not spelled here: they are the [`Field`] tables of the parameter
//! structs (`ModelParams::FIELDS`, `Gains::FIELDS`, ...), so their start values are the structs'
//! `Default` and their ranges the structs' validation. Choices (`controller.law`,
//! `options.derivatives`, `trajectory.kind`, ...) are FMI `<Enumeration>` types generated from
//! the Rust enums' [`Choice::ALL`].
//!
//! Value references are positions in the table. Names are structured (`load.position[1]`,
//! 1-based), units are declared in `UnitDefinitions`, frames are the paper's (`e3` down). The
//! table is built once per process ([`variables`]).

use controller::fields::{Bound, Field};
use controller::{
    CableFeedforward, Choice, DerivativeModel, Gains, GeometricGains, LawKind, LawOptions, LawSpec,
    ModelParams, TrajectoryKind,
};
use std::sync::OnceLock;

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

/// Where a parameter's value goes in the [`LawSpec`] the FMU builds its law from.
#[derive(Clone, Copy)]
pub enum Bind {
    Model(&'static Field<ModelParams>),
    Gain(&'static Field<Gains>),
    Geometric(&'static Field<GeometricGains>),
    Options(&'static Field<LawOptions>),
    YawD,
    Law,
    Derivatives,
    CableFeedforward,
}

impl Bind {
    /// The value in `spec` (for enumerations: the item's value).
    pub fn read(&self, spec: &LawSpec) -> f64 {
        match self {
            Bind::Model(f) => (f.get)(&spec.model),
            Bind::Gain(f) => (f.get)(&spec.gains),
            Bind::Geometric(f) => (f.get)(&spec.geometric),
            Bind::Options(f) => (f.get)(&spec.options),
            Bind::YawD => spec.yaw_d,
            Bind::Law => spec.kind.value() as f64,
            Bind::Derivatives => spec.options.derivatives.value() as f64,
            Bind::CableFeedforward => spec.options.cable_feedforward.value() as f64,
        }
    }

    /// Write `v` into `spec`; an enumeration value that is no item is refused (the message
    /// lists the items).
    pub fn write(&self, spec: &mut LawSpec, v: f64) -> Result<(), String> {
        let e = v as i64;
        match self {
            Bind::Model(f) => (f.set)(&mut spec.model, v),
            Bind::Gain(f) => (f.set)(&mut spec.gains, v),
            Bind::Geometric(f) => (f.set)(&mut spec.geometric, v),
            Bind::Options(f) => (f.set)(&mut spec.options, v),
            Bind::YawD => spec.yaw_d = v,
            Bind::Law => spec.kind = LawKind::try_from(e)?,
            Bind::Derivatives => spec.options.derivatives = DerivativeModel::try_from(e)?,
            Bind::CableFeedforward => {
                spec.options.cable_feedforward = CableFeedforward::try_from(e)?
            }
        }
        Ok(())
    }
}

/// One variable.
#[derive(Clone)]
pub struct Variable {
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
    /// For the law's parameters: where the value goes in the [`LawSpec`].
    pub bind: Option<Bind>,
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

/// Where the law's reference comes from (`reference.source`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceSource {
    Builtin,
    Inputs,
}

impl Choice for ReferenceSource {
    const WHAT: &'static str = "reference source";
    const ALL: &'static [Self] = &[ReferenceSource::Builtin, ReferenceSource::Inputs];
    fn name(self) -> &'static str {
        match self {
            ReferenceSource::Builtin => "builtin",
            ReferenceSource::Inputs => "inputs",
        }
    }
    fn help(self) -> &'static str {
        match self {
            ReferenceSource::Builtin => "the built-in trajectory (trajectory.*)",
            ReferenceSource::Inputs => "the reference.* inputs",
        }
    }
}
controller::choice_conversions!(ReferenceSource);

/// Value references of the variables the model reads or writes by name (the law's parameters
/// go through their [`Bind`]ings instead).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Index {
    // inputs: the measurement
    pub load_position: [usize; 3],
    pub load_velocity: [usize; 3],
    pub quad_position: [usize; 3],
    pub quad_velocity: [usize; 3],
    pub attitude: [usize; 4],
    /// `reference[k]`: `p_d^(k)` for k = 0..=5 (used when `reference.source` = inputs).
    pub reference: [[usize; 3]; 6],
    // outputs
    pub thrust: usize,
    pub body_rates: [usize; 3],
    pub e_p: [usize; 3],
    pub e_p_norm: usize,
    pub delta_l_hat: [usize; 3],
    pub delta_c_hat: [usize; 3],
    pub n_d: [usize; 3],
    pub t_x: usize,
    pub max_feasibility_p: usize,
    pub samples: usize,
    // the FMU's own parameters
    pub control_period: usize,
    pub reference_source: usize,
    pub trajectory_kind: usize,
    pub trajectory_speed: usize,
    pub trajectory_offset: [usize; 3],
    pub trajectory_velocity: [usize; 3],
}

/// The table, its enumeration types and its index.
#[derive(Clone)]
pub struct Variables {
    pub list: Vec<Variable>,
    pub types: Vec<EnumType>,
    pub index: Index,
}

impl std::fmt::Debug for Variables {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Variables({} variables)", self.list.len())
    }
}

impl Variables {
    /// The value reference of the variable called `name`.
    pub fn vr(&self, name: &str) -> Option<usize> {
        self.list.iter().position(|v| v.name == name)
    }
}

struct Builder {
    list: Vec<Variable>,
    types: Vec<EnumType>,
}

impl Builder {
    fn push(&mut self, v: Variable) -> usize {
        self.list.push(v);
        self.list.len() - 1
    }
    #[allow(clippy::too_many_arguments)]
    fn real(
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
    fn vec<const D: usize>(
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
    /// A parameter of the law from a [`Field`] of one of its parameter structs.
    fn field<T: Default>(
        &mut self,
        prefix: &str,
        f: &'static Field<T>,
        v: Variability,
        bind: Bind,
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
    fn choice<T: Choice>(
        &mut self,
        name: &str,
        type_name: &'static str,
        start: T,
        desc: &str,
        bind: Option<Bind>,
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
}

/// The table, built on first use and shared by every instance of the process.
pub fn variables() -> &'static Variables {
    static VARIABLES: OnceLock<Variables> = OnceLock::new();
    VARIABLES.get_or_init(build)
}

/// Build the table. The order here is the value-reference order.
fn build() -> Variables {
    use Causality::*;
    use Variability::*;
    let mut b = Builder {
        list: Vec::new(),
        types: Vec::new(),
    };
    let frame = "inertial frame, e3 down";
    let spec = LawSpec::default();
    // Inputs: the measurement (motion capture).
    let load_position = b.vec(
        "load.position",
        Input,
        Continuous,
        "m",
        [0.0; 3],
        &format!("Load position p_L, {frame}"),
    );
    let load_velocity = b.vec(
        "load.velocity",
        Input,
        Continuous,
        "m/s",
        [0.0; 3],
        &format!("Load velocity v_L, {frame}"),
    );
    let quad_position = b.vec(
        "quad.position",
        Input,
        Continuous,
        "m",
        [0.0, 0.0, -spec.model.ell],
        &format!("Quadrotor position p_Q (centre of mass), {frame}"),
    );
    let quad_velocity = b.vec(
        "quad.velocity",
        Input,
        Continuous,
        "m/s",
        [0.0; 3],
        &format!("Quadrotor velocity v_Q, {frame}"),
    );
    let attitude = b.vec(
        "quad.attitude",
        Input,
        Continuous,
        "",
        [1.0, 0.0, 0.0, 0.0],
        "Quadrotor attitude quaternion [w, x, y, z], body to inertial",
    );
    let names = [
        "reference.position",
        "reference.velocity",
        "reference.acceleration",
        "reference.jerk",
        "reference.snap",
        "reference.crackle",
    ];
    let units = ["m", "m/s", "m/s2", "m/s3", "m/s4", "m/s5"];
    let reference = std::array::from_fn(|k| {
        b.vec(names[k], Input, Continuous, units[k], [0.0; 3], &format!("External load reference: time derivative {k} of p_d (used when reference.source = inputs), {frame}"))
    });
    // Outputs: the command (21) and diagnostics.
    let thrust = b.real(
        "command.thrust",
        Output,
        Discrete,
        "N",
        0.0,
        Bound::FINITE,
        "Collective thrust T along -R e3, eq (6)",
    );
    let body_rates = b.vec(
        "command.body_rates",
        Output,
        Discrete,
        "rad/s",
        [0.0; 3],
        "Body angular velocity command omega_Q, body frame, eq (21)",
    );
    let e_p = b.vec(
        "diagnostics.e_p",
        Output,
        Discrete,
        "m",
        [0.0; 3],
        &format!("Load position error e_p = p_L - p_d, {frame}"),
    );
    let e_p_norm = b.real(
        "diagnostics.e_p_norm",
        Output,
        Discrete,
        "m",
        0.0,
        Bound::FINITE,
        "Load position error norm |e_p|",
    );
    let delta_l_hat = b.vec(
        "diagnostics.delta_l_hat",
        Output,
        Discrete,
        "m/s2",
        [0.0; 3],
        "Load UDE estimate of Delta_L, eq (14) (the UDE laws; 0 under the geometric law, which has no estimator)",
    );
    let delta_c_hat = b.vec(
        "diagnostics.delta_c_hat",
        Output,
        Discrete,
        "rad/s2",
        [0.0; 3],
        "Cable UDE estimate of Delta_C (the UDE laws; 0 under the geometric law)",
    );
    let n_d = b.vec(
        "diagnostics.n_d",
        Output,
        Discrete,
        "",
        [0.0, 0.0, -1.0],
        "Desired cable direction: n_d = F_xd/|F_xd| under the UDE laws, -q_c under the geometric law",
    );
    let t_x = b.real(
        "diagnostics.t_x",
        Output,
        Discrete,
        "N",
        0.0,
        Bound::FINITE,
        "Cable tension the law asks: T_x = n'F_xd, eq (10), under the UDE laws; -A'q under the geometric law",
    );
    let max_feasibility_p = b.real("diagnostics.max_feasibility_p", Output, Discrete, "", 0.0, Bound::FINITE, "Largest P(t) of Definition 1 over the reference so far (believed parameters; must stay < 1)");
    let samples = b.push(Variable {
        name: "diagnostics.samples".into(),
        kind: Kind::Integer,
        enumeration: None,
        causality: Output,
        variability: Discrete,
        unit: "",
        start: 0.0,
        bound: Bound::FINITE,
        description: "Control updates performed".into(),
        bind: None,
    });
    // Parameters of the law: the parameter structs' field tables.
    for f in &ModelParams::FIELDS {
        let desc_model = b.field("model", f, Fixed, Bind::Model(f));
        b.list[desc_model].description = format!("{} the controller believes", f.doc);
    }
    for f in &Gains::FIELDS {
        b.field("gains", f, Tunable, Bind::Gain(f));
    }
    let yaw_d = b.real(
        "reference.yaw",
        Parameter,
        Tunable,
        "rad",
        spec.yaw_d,
        Bound::FINITE,
        "Desired yaw psi_d",
    );
    b.list[yaw_d].bind = Some(Bind::YawD);
    let control_period = b.real(
        "control.period",
        Parameter,
        Fixed,
        "s",
        0.001,
        Bound::positive(1e3),
        "Control period: the law is sampled on the grid startTime + k*period inside each doStep",
    );
    let reference_source = b.choice(
        "reference.source",
        "ReferenceSource",
        ReferenceSource::Builtin,
        "Where the load reference comes from",
        None,
    );
    let trajectory_kind = b.choice(
        "trajectory.kind",
        "TrajectoryKind",
        TrajectoryKind::Lissajous,
        "Built-in trajectory",
        None,
    );
    let trajectory_speed = b.real(
        "trajectory.speed",
        Parameter,
        Fixed,
        "m/s",
        0.5,
        Bound::non_negative(f64::INFINITY),
        "Speed v_d along the Lissajous or Sec. VII-B4 curve",
    );
    let trajectory_offset = b.vec(
        "trajectory.offset",
        Parameter,
        Fixed,
        "m",
        [0.0; 3],
        &format!("Trajectory offset (hover point, line start), {frame}"),
    );
    let trajectory_velocity = b.vec(
        "trajectory.velocity",
        Parameter,
        Fixed,
        "m/s",
        [0.0, 1.0, 0.0],
        &format!("Line velocity, {frame}"),
    );
    b.choice(
        "options.derivatives",
        "DerivativeModel",
        spec.options.derivatives,
        "Along which model the ude law differentiates its signals",
        Some(Bind::Derivatives),
    );
    for f in &LawOptions::FIELDS {
        b.field("options", f, Fixed, Bind::Options(f));
    }
    b.choice(
        "options.cable_feedforward",
        "CableFeedforward",
        spec.options.cable_feedforward,
        "Coefficient of n_d in W",
        Some(Bind::CableFeedforward),
    );
    b.choice(
        "controller.law",
        "LawKind",
        spec.kind,
        "The control law",
        Some(Bind::Law),
    );
    for f in &GeometricGains::FIELDS {
        b.field("geometric", f, Tunable, Bind::Geometric(f));
    }
    let index = Index {
        load_position,
        load_velocity,
        quad_position,
        quad_velocity,
        attitude,
        reference,
        thrust,
        body_rates,
        e_p,
        e_p_norm,
        delta_l_hat,
        delta_c_hat,
        n_d,
        t_x,
        max_feasibility_p,
        samples,
        control_period,
        reference_source,
        trajectory_kind,
        trajectory_speed,
        trajectory_offset,
        trajectory_velocity,
    };
    Variables {
        list: b.list,
        types: b.types,
        index,
    }
}

impl Variable {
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
