//! The plant FMU's variables: one declarative table (value references, units, ranges, bindings)
//! from which both the model's index and `modelDescription.xml` are generated.
//!
//! The outputs carry exactly the names of the controller FMU's inputs (`load.position[1]`,
//! `quad.attitude[1]`, ...) and the inputs exactly the names of its outputs (`command.thrust`,
//! `command.body_rates[1]`), so a tool connects the two FMUs by name. The parameters are the
//! plant's parameter structs' `Field` tables (true masses and cable length, airframe, rate loop),
//! the initial state of a scenario and the Sec. VI Brownian disturbance; their start values are
//! the Rust defaults (the paper's values), their ranges the Rust validation's.

use controller::fields::{Bound, Field};
use controller::{Choice, ModelParams};
use mujoco_plant::{Airframe, Integrator, RateLoopParams};
use qsls::disturbance::DisturbanceConfig;
use qsls::plant::config::{InitialConfig, PlantConfig, PlantKind};
use qsls_fmi::unload::UntilUnload;
pub use qsls_fmi::variables::{Builder, Causality, Kind, Variability, Variable};

/// Everything the plant FMU builds its plant from.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PlantSpec {
    /// The plant and its true parameters.
    pub plant: PlantConfig,
    /// The initial state (a scenario's `initial`).
    pub initial: InitialConfig,
    /// The Sec. VI Brownian disturbance (only `brownian`, `seed`, `noise_power` and
    /// `sample_time_s` are parameters).
    pub disturbance: DisturbanceConfig,
    /// The physics step [s].
    pub dt: f64,
}

impl PlantSpec {
    /// The defaults: the paper's vehicle, initial state and disturbance, a 1 ms step.
    pub fn paper() -> Self {
        PlantSpec {
            dt: 1e-3,
            ..PlantSpec::default()
        }
    }
}

/// On or off.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Switch {
    Off,
    On,
}

impl Choice for Switch {
    const WHAT: &'static str = "switch";
    const ALL: &'static [Self] = &[Switch::Off, Switch::On];
    fn name(self) -> &'static str {
        match self {
            Switch::Off => "off",
            Switch::On => "on",
        }
    }
    fn help(self) -> &'static str {
        match self {
            Switch::Off => "off",
            Switch::On => "on",
        }
    }
}
controller::choice_conversions!(Switch);

/// Where a parameter's value goes in the [`PlantSpec`].
#[derive(Clone, Copy)]
pub enum Bind {
    Kind,
    Model(&'static Field<ModelParams>),
    Airframe(&'static Field<Airframe>),
    Inertia(usize),
    TetherOffset(usize),
    RateGain(usize),
    LoadPosition(usize),
    LoadVelocity(usize),
    CableDirection(usize),
    CableRate(usize),
    Yaw,
    Brownian,
    Seed,
    Disturbance(&'static Field<DisturbanceConfig>),
    Dt,
    Integrator,
}

impl Bind {
    /// The value in `spec` (for enumerations: the item's value).
    pub fn read(&self, spec: &PlantSpec) -> f64 {
        let (p, i, d) = (&spec.plant, &spec.initial, &spec.disturbance);
        match *self {
            Bind::Kind => p.kind.value() as f64,
            Bind::Model(f) => (f.get)(&p.model),
            Bind::Airframe(f) => (f.get)(&p.airframe),
            Bind::Inertia(k) => p.airframe.inertia[k],
            Bind::TetherOffset(k) => p.airframe.tether_offset[k],
            Bind::RateGain(k) => p.rate_loop.gains[k],
            Bind::LoadPosition(k) => i.load_position[k],
            Bind::LoadVelocity(k) => i.load_velocity[k],
            Bind::CableDirection(k) => i.cable_direction[k],
            Bind::CableRate(k) => i.cable_rate[k],
            Bind::Yaw => i.yaw,
            Bind::Brownian => (if d.brownian { Switch::On } else { Switch::Off }).value() as f64,
            Bind::Seed => d.seed as f64,
            Bind::Disturbance(f) => (f.get)(d),
            Bind::Dt => spec.dt,
            Bind::Integrator => p.mujoco.integrator.value() as f64,
        }
    }

    /// Write `v` into `spec`; an enumeration value that is no item is refused.
    pub fn write(&self, spec: &mut PlantSpec, v: f64) -> Result<(), String> {
        let (p, i, d) = (&mut spec.plant, &mut spec.initial, &mut spec.disturbance);
        match *self {
            Bind::Kind => p.kind = PlantKind::try_from(v as i64)?,
            Bind::Model(f) => (f.set)(&mut p.model, v),
            Bind::Airframe(f) => (f.set)(&mut p.airframe, v),
            Bind::Inertia(k) => p.airframe.inertia[k] = v,
            Bind::TetherOffset(k) => p.airframe.tether_offset[k] = v,
            Bind::RateGain(k) => p.rate_loop.gains[k] = v,
            Bind::LoadPosition(k) => i.load_position[k] = v,
            Bind::LoadVelocity(k) => i.load_velocity[k] = v,
            Bind::CableDirection(k) => i.cable_direction[k] = v,
            Bind::CableRate(k) => i.cable_rate[k] = v,
            Bind::Yaw => i.yaw = v,
            Bind::Brownian => d.brownian = Switch::try_from(v as i64)? == Switch::On,
            Bind::Seed => d.seed = v as u64,
            Bind::Disturbance(f) => (f.set)(d, v),
            Bind::Dt => spec.dt = v,
            Bind::Integrator => p.mujoco.integrator = Integrator::try_from(v as i64)?,
        }
        Ok(())
    }
}

/// Value references of the variables the model reads or writes by name.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Index {
    // inputs
    pub thrust: usize,
    pub body_rates: [usize; 3],
    pub load_force: [usize; 3],
    pub quad_force: [usize; 3],
    // outputs
    pub load_position: [usize; 3],
    pub load_velocity: [usize; 3],
    pub quad_position: [usize; 3],
    pub quad_velocity: [usize; 3],
    pub attitude: [usize; 4],
    pub tension: usize,
    pub slack: usize,
}

/// The plant FMU's table and its index.
pub type Variables = qsls_fmi::variables::Indexed<Bind, Index>;

/// The table, built on first use, shared by every instance of the process and freed when the
/// host unloads the library (`qsls_fmi::unload`).
pub fn variables() -> &'static Variables {
    static VARIABLES: UntilUnload<Variables> = UntilUnload::new();
    VARIABLES.get_or_init(build)
}

/// A parameter bound to `bind`, its start the default spec's value.
#[allow(clippy::too_many_arguments)]
fn param(
    b: &mut Builder<Bind>,
    spec: &PlantSpec,
    name: &str,
    unit: &'static str,
    bound: Bound,
    desc: &str,
    bind: Bind,
) -> usize {
    let i = b.real(
        name,
        Causality::Parameter,
        Variability::Fixed,
        unit,
        bind.read(spec),
        bound,
        desc,
    );
    b.list[i].bind = Some(bind);
    i
}

/// Three parameters `name[1..3]` bound to `bind(k)`.
#[allow(clippy::too_many_arguments)]
fn param3(
    b: &mut Builder<Bind>,
    spec: &PlantSpec,
    name: &str,
    unit: &'static str,
    bound: Bound,
    desc: &str,
    bind: fn(usize) -> Bind,
) {
    for k in 0..3 {
        param(
            b,
            spec,
            &format!("{name}[{}]", k + 1),
            unit,
            bound,
            &format!("{desc}, component {}", k + 1),
            bind(k),
        );
    }
}

/// Build the table. The order here is the value-reference order.
fn build() -> Variables {
    use Causality::*;
    use Variability::*;
    let mut b: Builder<Bind> = Builder::default();
    let frame = "inertial frame, e3 down";
    let spec = PlantSpec::paper();
    // Inputs: the controller's command and optional external forces.
    let thrust = b.real(
        "command.thrust",
        Input,
        Continuous,
        "N",
        0.0,
        Bound::FINITE,
        "Collective thrust T along -R e3 (the controller FMU's output of the same name)",
    );
    let body_rates = b.vec(
        "command.body_rates",
        Input,
        Continuous,
        "rad/s",
        [0.0; 3],
        "Commanded body angular velocity omega_Q, body frame, for the plant's rate loop (analytic plant: the body rate itself)",
    );
    let load_force = b.vec(
        "external.load_force",
        Input,
        Continuous,
        "N",
        [0.0; 3],
        &format!("External force on the load, added to the Brownian disturbance, {frame}"),
    );
    let quad_force = b.vec(
        "external.quad_force",
        Input,
        Continuous,
        "N",
        [0.0; 3],
        &format!("External force on the quadrotor (at its centre of mass), {frame}"),
    );
    // Outputs: the measurement, with the controller FMU's input names.
    let load_position = b.vec(
        "load.position",
        Output,
        Discrete,
        "m",
        [0.0; 3],
        &format!("Load position p_L, {frame}"),
    );
    let load_velocity = b.vec(
        "load.velocity",
        Output,
        Discrete,
        "m/s",
        [0.0; 3],
        &format!("Load velocity v_L, {frame}"),
    );
    let quad_position = b.vec(
        "quad.position",
        Output,
        Discrete,
        "m",
        [0.0; 3],
        &format!("Quadrotor position p_Q (centre of mass), {frame}"),
    );
    let quad_velocity = b.vec(
        "quad.velocity",
        Output,
        Discrete,
        "m/s",
        [0.0; 3],
        &format!("Quadrotor velocity v_Q, {frame}"),
    );
    let attitude = b.vec(
        "quad.attitude",
        Output,
        Discrete,
        "",
        [1.0, 0.0, 0.0, 0.0],
        "Quadrotor attitude quaternion [w, x, y, z], body to inertial",
    );
    let tension = b.real(
        "cable.tension",
        Output,
        Discrete,
        "N",
        0.0,
        Bound::FINITE,
        "Cable tension during the last physics step (0 when slack; the analytic plant's always-taut cable reports what it needed, negative for a push)",
    );
    let slack = b.push(Variable {
        name: "cable.slack".into(),
        kind: Kind::Integer,
        enumeration: None,
        causality: Output,
        variability: Discrete,
        unit: "",
        start: 0.0,
        bound: Bound::FINITE,
        description: "1 if the cable was slack at the end of the last physics step, else 0 (a slack cable is physics, not an error)".into(),
        bind: None,
    });
    // Parameters.
    b.choice(
        "plant.kind",
        "PlantKind",
        spec.plant.kind,
        "Which plant",
        Some(Bind::Kind),
    );
    param(
        &mut b,
        &spec,
        "plant.dt",
        "s",
        Bound {
            min: mujoco_plant::vehicle::MIN_TIMESTEP_S,
            min_exclusive: false,
            max: mujoco_plant::vehicle::MAX_TIMESTEP_S,
        },
        "Physics step: the plant steps on the grid startTime + k*dt inside each doStep",
        Bind::Dt,
    );
    b.choice(
        "mujoco.integrator",
        "Integrator",
        spec.plant.mujoco.integrator,
        "MuJoCo's integrator (plant.kind = mujoco)",
        Some(Bind::Integrator),
    );
    for f in &ModelParams::FIELDS {
        let i = b.field("model", f, Fixed, Bind::Model(f));
        b.list[i].description = format!("{} (true)", f.doc);
    }
    for f in &Airframe::FIELDS {
        b.field("airframe", f, Fixed, Bind::Airframe(f));
    }
    param3(
        &mut b,
        &spec,
        "airframe.inertia",
        "kg.m2",
        Airframe::INERTIA,
        "Principal moment of inertia of the quadrotor, body frame (rigid plants)",
        Bind::Inertia,
    );
    param3(
        &mut b,
        &spec,
        "airframe.tether_offset",
        "m",
        Airframe::TETHER_OFFSET,
        "Tether point relative to the centre of mass, body frame (rigid plants)",
        Bind::TetherOffset,
    );
    param3(
        &mut b,
        &spec,
        "rate_loop.gains",
        "1/s",
        RateLoopParams::GAIN,
        "Proportional gain of the flight controller's body-rate loop (rigid plants)",
        Bind::RateGain,
    );
    param3(
        &mut b,
        &spec,
        "initial.load_position",
        "m",
        InitialConfig::POSITION,
        &format!("Initial load position, {frame}"),
        Bind::LoadPosition,
    );
    param3(
        &mut b,
        &spec,
        "initial.load_velocity",
        "m/s",
        InitialConfig::VELOCITY,
        &format!("Initial load velocity, {frame}"),
        Bind::LoadVelocity,
    );
    param3(
        &mut b,
        &spec,
        "initial.cable_direction",
        "",
        InitialConfig::DIRECTION,
        "Initial cable direction n (load to quadrotor; normalised on use)",
        Bind::CableDirection,
    );
    param3(
        &mut b,
        &spec,
        "initial.cable_rate",
        "rad/s",
        InitialConfig::CABLE_RATE,
        "Initial cable angular velocity",
        Bind::CableRate,
    );
    param(
        &mut b,
        &spec,
        "initial.yaw",
        "rad",
        InitialConfig::YAW,
        "Initial yaw (R(0) a rotation about e3)",
        Bind::Yaw,
    );
    b.choice(
        "disturbance.brownian",
        "Switch",
        if spec.disturbance.brownian {
            Switch::On
        } else {
            Switch::Off
        },
        "The Sec. VI Brownian disturbance on both bodies",
        Some(Bind::Brownian),
    );
    let seed = b.push(Variable {
        name: "disturbance.seed".into(),
        kind: Kind::Integer,
        enumeration: None,
        causality: Parameter,
        variability: Fixed,
        unit: "",
        start: spec.disturbance.seed as f64,
        bound: Bound::non_negative(2_147_483_647.0),
        description: "Seed of the Brownian disturbance".into(),
        bind: Some(Bind::Seed),
    });
    let _ = seed;
    for f in DisturbanceConfig::FIELDS.iter().take(2) {
        b.field("disturbance", f, Fixed, Bind::Disturbance(f));
    }
    let index = Index {
        thrust,
        body_rates,
        load_force,
        quad_force,
        load_position,
        load_velocity,
        quad_position,
        quad_velocity,
        attitude,
        tension,
        slack,
    };
    qsls_fmi::variables::Indexed {
        table: b.finish(),
        index,
    }
}
