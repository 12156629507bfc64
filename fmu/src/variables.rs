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
    AttitudePrediction, CableFeedforward, CableLengthSource, Choice, DerivativeModel, GainSchedule,
    Gains, GeometricGains, LawKind, LawOptions, LawSpec, LoadMassSource, ModelParams,
    TrajectoryKind, VelocityEstimate,
};
use qsls_fmi::unload::UntilUnload;
pub use qsls_fmi::variables::{Builder, Causality, EnumType, Kind, UNITS, Variability, Variable};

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
    GainSchedule,
    CableLength,
    LoadMass,
    AttitudePrediction,
    VelocityEstimate,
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
            Bind::GainSchedule => spec.options.gain_schedule.value() as f64,
            Bind::CableLength => spec.options.cable_length.value() as f64,
            Bind::LoadMass => spec.options.load_mass.value() as f64,
            Bind::AttitudePrediction => spec.options.attitude_prediction.value() as f64,
            Bind::VelocityEstimate => spec.options.velocity_estimate.value() as f64,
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
            Bind::GainSchedule => spec.options.gain_schedule = GainSchedule::try_from(e)?,
            Bind::CableLength => spec.options.cable_length = CableLengthSource::try_from(e)?,
            Bind::LoadMass => spec.options.load_mass = LoadMassSource::try_from(e)?,
            Bind::AttitudePrediction => {
                spec.options.attitude_prediction = AttitudePrediction::try_from(e)?
            }
            Bind::VelocityEstimate => {
                spec.options.velocity_estimate = VelocityEstimate::try_from(e)?
            }
        }
        Ok(())
    }
}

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

/// What a control sample does with inputs that are not a measurement of the system (a
/// quaternion of norm 0, the load and the quadrotor at the same point), as a co-simulation
/// master's inputs are before its first data transfer (`control.invalid_input`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InvalidInput {
    Error,
    Hold,
}

impl Choice for InvalidInput {
    const WHAT: &'static str = "invalid-input policy";
    const ALL: &'static [Self] = &[InvalidInput::Error, InvalidInput::Hold];
    fn name(self) -> &'static str {
        match self {
            InvalidInput::Error => "error",
            InvalidInput::Hold => "hold",
        }
    }
    fn help(self) -> &'static str {
        match self {
            InvalidInput::Error => "fmi2DoStep returns fmi2Discard",
            InvalidInput::Hold => {
                "the sample keeps the previous command and counts in diagnostics.held_samples"
            }
        }
    }
}
controller::choice_conversions!(InvalidInput);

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
    /// The load mass and cable length the law used, and whether that length is the measured one.
    pub m_l: usize,
    pub ell: usize,
    pub ell_measured: usize,
    pub samples: usize,
    pub held_samples: usize,
    // the FMU's own parameters
    pub control_period: usize,
    pub invalid_input: usize,
    pub reference_source: usize,
    pub trajectory_kind: usize,
    pub trajectory_speed: usize,
    pub trajectory_offset: [usize; 3],
    pub trajectory_velocity: [usize; 3],
}

/// The controller FMU's table and its index.
pub type Variables = qsls_fmi::variables::Indexed<Bind, Index>;

/// The table, built on first use, shared by every instance of the process and freed when the
/// host unloads the library (`qsls_fmi::unload`).
pub fn variables() -> &'static Variables {
    static VARIABLES: UntilUnload<Variables> = UntilUnload::new();
    VARIABLES.get_or_init(build)
}

/// Build the table. The order here is the value-reference order.
fn build() -> Variables {
    use Causality::*;
    use Variability::*;
    let mut b: Builder<Bind> = Builder::default();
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
    let m_l = b.real(
        "estimate.m_l",
        Output,
        Discrete,
        "kg",
        spec.model.m_l,
        Bound::FINITE,
        "Load mass the law used: estimated online with options.load_mass = estimated (docs/control-law.md section 10), else the told model.m_l",
    );
    let ell = b.real(
        "estimate.ell",
        Output,
        Discrete,
        "m",
        spec.model.ell,
        Bound::FINITE,
        "Cable length the law used: measured from the positions with options.cable_length = measured (docs/control-law.md section 9), else the told model.ell",
    );
    let ell_measured = b.real(
        "estimate.ell_measured",
        Output,
        Discrete,
        "",
        0.0,
        Bound::FINITE,
        "1 when estimate.ell is the measured cable length, 0 when it is the told one",
    );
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
    let held_samples = b.push(Variable {
        name: "diagnostics.held_samples".into(),
        kind: Kind::Integer,
        enumeration: None,
        causality: Output,
        variability: Discrete,
        unit: "",
        start: 0.0,
        bound: Bound::FINITE,
        description: "Control samples that held the previous command because the inputs were not a measurement (control.invalid_input = hold)".into(),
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
    // a physical lower bound: no flight computer samples faster than 1 MHz
    const CONTROL_PERIOD: Bound = Bound {
        min: 1e-6,
        min_exclusive: false,
        max: 1e3,
    };
    let control_period = b.real(
        "control.period",
        Parameter,
        Fixed,
        "s",
        0.001,
        CONTROL_PERIOD,
        "Control period: the law is sampled on the grid startTime + k*period inside each doStep",
    );
    let invalid_input = b.choice(
        "control.invalid_input",
        "InvalidInput",
        InvalidInput::Error,
        "What a sample does with inputs that are no measurement (a zero quaternion, the load at the quadrotor)",
        None,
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
    for f in &LawOptions::DECLARED {
        b.field("options", f, Fixed, Bind::Options(f));
    }
    b.choice(
        "options.gain_schedule",
        "GainSchedule",
        spec.options.gain_schedule,
        "How the ude law's inner gains follow the declared control period and actuator lag",
        Some(Bind::GainSchedule),
    );
    b.choice(
        "options.cable_length",
        "CableLengthSource",
        spec.options.cable_length,
        "Which cable length the ude law uses",
        Some(Bind::CableLength),
    );
    b.choice(
        "options.load_mass",
        "LoadMassSource",
        spec.options.load_mass,
        "Which load mass the ude law uses",
        Some(Bind::LoadMass),
    );
    b.choice(
        "options.attitude_prediction",
        "AttitudePrediction",
        spec.options.attitude_prediction,
        "Which attitude the ude law sees: the measured one, or the one its held body-rate commands will reach through the declared rate loop and motors",
        Some(Bind::AttitudePrediction),
    );
    b.choice(
        "options.velocity_estimate",
        "VelocityEstimate",
        spec.options.velocity_estimate,
        "Which velocities the ude law uses under a declared velocity filter (options.velocity_cutoff_hz): the measured ones, or its own observer's, without the filter's lag",
        Some(Bind::VelocityEstimate),
    );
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
        m_l,
        ell,
        ell_measured,
        samples,
        held_samples,
        control_period,
        invalid_input,
        reference_source,
        trajectory_kind,
        trajectory_speed,
        trajectory_offset,
        trajectory_velocity,
    };
    qsls_fmi::variables::Indexed {
        table: b.finish(),
        index,
    }
}
