//! The FMU's variables: one table, from which both the Rust side (value references, the
//! [`Index`] the model reads through) and `modelDescription.xml` are generated.
//!
//! Value references are positions in the table. Names are structured (`load.position[1]`,
//! 1-based), units are declared in `UnitDefinitions`, frames are the paper's (`e3` down).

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

/// FMI 2 base type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
}

/// One variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub kind: Kind,
    pub causality: Causality,
    pub variability: Variability,
    /// Unit name from [`UNITS`] ("" for none).
    pub unit: &'static str,
    pub start: f64,
    /// Declared in the XML and enforced on set.
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// `min` itself is not allowed (masses, lengths, periods must be > min).
    pub exclusive_min: bool,
    pub description: String,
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

/// Value references of every variable the model reads or writes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Index {
    // inputs: the measurement
    pub load_position: [usize; 3],
    pub load_velocity: [usize; 3],
    pub quad_position: [usize; 3],
    pub quad_velocity: [usize; 3],
    pub attitude: [usize; 4],
    /// `reference[k]`: `p_d^(k)` for k = 0..=5 (used when `reference.source` = 1).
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
    // parameters
    pub m_q: usize,
    pub m_l: usize,
    pub ell: usize,
    pub g: usize,
    /// k_p, k_2, k_n, k_omega, k_psi, k_omega_q, k_l, k_c
    pub gains: [usize; 10],
    pub yaw_d: usize,
    pub control_period: usize,
    pub reference_source: usize,
    pub trajectory_kind: usize,
    pub trajectory_speed: usize,
    pub trajectory_offset: [usize; 3],
    pub trajectory_velocity: [usize; 3],
    pub option_derivatives: usize,
    pub option_cable_feedforward: usize,
    pub option_numdiff_cutoff: usize,
    /// 0: the UDE law; 1: the geometric baseline.
    pub law: usize,
    /// k_x, k_v, k_q, k_omega, k_r of the geometric baseline
    pub geometric_gains: [usize; 5],
}

/// The table and its index.
#[derive(Clone, Debug)]
pub struct Variables {
    pub list: Vec<Variable>,
    pub index: Index,
}

struct Builder {
    list: Vec<Variable>,
}

/// `(min, max, min excluded)`.
type Range = (Option<f64>, Option<f64>, bool);
const ANY: Range = (None, None, false);
const POSITIVE: Range = (Some(0.0), None, true);

impl Builder {
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        name: String,
        kind: Kind,
        causality: Causality,
        variability: Variability,
        unit: &'static str,
        start: f64,
        range: Range,
        description: String,
    ) -> usize {
        self.list.push(Variable {
            name,
            kind,
            causality,
            variability,
            unit,
            start,
            min: range.0,
            max: range.1,
            exclusive_min: range.2,
            description,
        });
        self.list.len() - 1
    }
    fn real(
        &mut self,
        name: &str,
        c: Causality,
        v: Variability,
        unit: &'static str,
        start: f64,
        range: Range,
        desc: &str,
    ) -> usize {
        self.push(
            name.into(),
            Kind::Real,
            c,
            v,
            unit,
            start,
            range,
            desc.into(),
        )
    }
    fn non_negative(
        &mut self,
        name: &str,
        v: Variability,
        unit: &'static str,
        start: f64,
        desc: &str,
    ) -> usize {
        self.push(
            name.into(),
            Kind::Real,
            Causality::Parameter,
            v,
            unit,
            start,
            (Some(0.0), None, false),
            desc.into(),
        )
    }
    fn choice(&mut self, name: &str, max: i32, start: i32, desc: &str) -> usize {
        self.push(
            name.into(),
            Kind::Integer,
            Causality::Parameter,
            Variability::Fixed,
            "",
            start as f64,
            (Some(0.0), Some(max as f64), false),
            desc.into(),
        )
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
                ANY,
                &format!("{desc}, component {}", i + 1),
            )
        })
    }
}

/// Build the table. The order here is the value-reference order.
pub fn variables() -> Variables {
    use Causality::*;
    use Variability::*;
    let mut b = Builder { list: Vec::new() };
    let frame = "inertial frame, e3 down";
    // Inputs: the measurement (motion capture).
    let load_position = b.vec(
        "load.position",
        Input,
        Continuous,
        "m",
        [0.0, 0.0, 0.0],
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
        [0.0, 0.0, -0.6],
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
        b.vec(names[k], Input, Continuous, units[k], [0.0; 3], &format!("External load reference: time derivative {k} of p_d (used when reference.source = 1), {frame}"))
    });
    // Outputs: the command (21) and diagnostics.
    let thrust = b.real(
        "command.thrust",
        Output,
        Discrete,
        "N",
        0.0,
        ANY,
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
        ANY,
        "Load position error norm |e_p|",
    );
    let delta_l_hat = b.vec(
        "diagnostics.delta_l_hat",
        Output,
        Discrete,
        "m/s2",
        [0.0; 3],
        "Load UDE estimate of Delta_L, eq (14)",
    );
    let delta_c_hat = b.vec(
        "diagnostics.delta_c_hat",
        Output,
        Discrete,
        "rad/s2",
        [0.0; 3],
        "Cable UDE estimate of Delta_C",
    );
    let n_d = b.vec(
        "diagnostics.n_d",
        Output,
        Discrete,
        "",
        [0.0, 0.0, -1.0],
        "Desired cable direction n_d = F_xd/|F_xd|",
    );
    let t_x = b.real(
        "diagnostics.t_x",
        Output,
        Discrete,
        "N",
        0.0,
        ANY,
        "Desired cable tension T_x = n'F_xd, eq (10)",
    );
    let max_feasibility_p = b.real("diagnostics.max_feasibility_p", Output, Discrete, "", 0.0, ANY, "Largest P(t) of Definition 1 over the reference so far (believed parameters; must stay < 1)");
    let samples = b.push(
        "diagnostics.samples".into(),
        Kind::Integer,
        Output,
        Discrete,
        "",
        0.0,
        (None, None, false),
        "Control updates performed".into(),
    );
    // Parameters.
    let m_q = b.real(
        "model.m_q",
        Parameter,
        Fixed,
        "kg",
        0.21,
        POSITIVE,
        "Quadrotor mass the controller believes",
    );
    let m_l = b.real(
        "model.m_l",
        Parameter,
        Fixed,
        "kg",
        0.05,
        POSITIVE,
        "Load mass the controller believes",
    );
    let ell = b.real(
        "model.ell",
        Parameter,
        Fixed,
        "m",
        0.6,
        POSITIVE,
        "Cable length the controller believes",
    );
    let g = b.real(
        "model.g",
        Parameter,
        Fixed,
        "m/s2",
        9.81,
        POSITIVE,
        "Gravitational acceleration (along +e3, down)",
    );
    let gain_names = [
        ("gains.k_p", 1.0, "Position gain k_p in e = k_p e_p + e_v"),
        ("gains.k_2", 1.0, "Coupling error gain k_2, eq (13)"),
        ("gains.k_n", 2.0, "Cable direction gain k_n"),
        ("gains.k_omega", 2.0, "Cable rate gain k_omega"),
        ("gains.k_psi", 2.0, "Yaw gain k_psi, eq (21)"),
        (
            "gains.k_omega_q",
            4.0,
            "Thrust direction gain k_omegaQ, eq (21)",
        ),
        ("gains.k_l", 10.0, "Load UDE bandwidth k_L (0 turns it off)"),
        (
            "gains.k_c",
            10.0,
            "Cable UDE bandwidth k_C (0 turns it off)",
        ),
        (
            "gains.k_x",
            controller::Gains::default().k_x,
            "Bandwidth k_X of the filter for the disturbance-aware model's load constant c_L (design.md 9)",
        ),
        (
            "gains.k_y",
            controller::Gains::default().k_y,
            "Bandwidth k_Y of the filter for the disturbance-aware model's cable constant c_C (design.md 9)",
        ),
    ];
    let gains = gain_names.map(|(n, start, d)| b.non_negative(n, Tunable, "1/s", start, d));
    let yaw_d = b.real(
        "reference.yaw",
        Parameter,
        Tunable,
        "rad",
        0.0,
        ANY,
        "Desired yaw psi_d",
    );
    let control_period = b.real(
        "control.period",
        Parameter,
        Fixed,
        "s",
        0.001,
        POSITIVE,
        "Control period: the law is sampled on the grid startTime + k*period inside each doStep",
    );
    let reference_source = b.choice(
        "reference.source",
        1,
        0,
        "0: the built-in trajectory (trajectory.*); 1: the reference.* inputs",
    );
    let trajectory_kind = b.choice("trajectory.kind", 3, 2, "Built-in trajectory: 0 hover at offset; 1 line offset + velocity*t; 2 spherical Lissajous (26) + offset; 3 the Sec. VII-B4 curve + offset");
    let trajectory_speed = b.non_negative(
        "trajectory.speed",
        Fixed,
        "m/s",
        0.5,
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
    let option_derivatives = b.choice("options.derivatives", 3, 0, "0: exact derivatives along the disturbance-aware closed-loop model (design.md 9, filters gains.k_x, gains.k_y); 1: the paper's nominal definition (unstable, for comparison); 2: backward differences low-passed at options.numdiff_cutoff (the ude-numdiff baseline); 3: exact derivatives along the disturbance-free closed-loop model (design.md 8)");
    let option_numdiff_cutoff = b.real(
        "options.numdiff_cutoff",
        Parameter,
        Fixed,
        "Hz",
        controller::LawOptions::default().numdiff_cutoff_hz,
        POSITIVE,
        "Cut-off of the first-order low-pass on each numerical derivative (options.derivatives = 2)",
    );
    let option_cable_feedforward = b.choice(
        "options.cable_feedforward",
        1,
        0,
        "Coefficient of n_d in W: 0: 1 as (17) implies; 1: k_n as (20) prints",
    );
    let law = b.choice(
        "controller.law",
        1,
        0,
        "0: the UDE law (gains.*, options.*); 1: the geometric baseline of Sreenath, Lee and Kumar, CDC 2013 (geometric.*)",
    );
    let g0 = controller::GeometricGains::default();
    let geometric_names = [
        (
            "geometric.k_x",
            "N/m",
            g0.k_x,
            "Geometric baseline: load position gain k_x",
        ),
        (
            "geometric.k_v",
            "N.s/m",
            g0.k_v,
            "Geometric baseline: load velocity gain k_v",
        ),
        (
            "geometric.k_q",
            "N",
            g0.k_q,
            "Geometric baseline: cable direction gain k_q",
        ),
        (
            "geometric.k_omega",
            "N.s",
            g0.k_omega,
            "Geometric baseline: cable rate gain k_omega",
        ),
        (
            "geometric.k_r",
            "1/s",
            g0.k_r,
            "Geometric baseline: attitude gain k_R of the body-rate command",
        ),
    ];
    let geometric_gains =
        geometric_names.map(|(n, unit, start, d)| b.non_negative(n, Tunable, unit, start, d));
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
        m_q,
        m_l,
        ell,
        g,
        gains,
        yaw_d,
        control_period,
        reference_source,
        trajectory_kind,
        trajectory_speed,
        trajectory_offset,
        trajectory_velocity,
        option_derivatives,
        option_cable_feedforward,
        option_numdiff_cutoff,
        law,
        geometric_gains,
    };
    Variables {
        list: b.list,
        index,
    }
}

impl Variable {
    /// Whether `v` is an acceptable value, or why not.
    pub fn check(&self, v: f64) -> Result<(), String> {
        if !v.is_finite() {
            return Err(format!("{} = {v} is not finite", self.name));
        }
        if let Some(min) = self.min {
            if v < min || (self.exclusive_min && v == min) {
                let op = if self.exclusive_min { ">" } else { ">=" };
                return Err(format!("{} = {v} must be {op} {min}", self.name));
            }
        }
        if let Some(max) = self.max {
            if v > max {
                return Err(format!("{} = {v} must be <= {max}", self.name));
            }
        }
        Ok(())
    }
}
