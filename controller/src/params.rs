//! Parameters as data, with the paper's values (Sec. VI) as documented defaults.

use crate::choice::Choice;
use crate::fields::{Bound, Field, check_fields};
use crate::{choice_conversions, field};
use serde::{Deserialize, Serialize};

/// Physical parameters of the quadrotor-slung-load system. The controller holds the values it
/// **believes**; the plant holds the true ones; they may differ (that is what the UDEs absorb).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelParams {
    /// Quadrotor mass `m_Q` [kg]. Default 0.21 (Sec. VI).
    pub m_q: f64,
    /// Load mass `m_L` [kg]. Default 0.05 (Sec. VI).
    pub m_l: f64,
    /// Cable length `ℓ` [m]. Default 0.6 (Sec. VI).
    pub ell: f64,
    /// Gravitational acceleration `g` [m/s²], along `+e3` (down). Default 9.81.
    pub g: f64,
}

impl Default for ModelParams {
    fn default() -> Self {
        ModelParams {
            m_q: 0.21,
            m_l: 0.05,
            ell: 0.6,
            g: 9.81,
        }
    }
}

impl ModelParams {
    /// Every field, with its unit and admissible range (a 1e9 m cable is refused like a
    /// negative one).
    pub const FIELDS: [Field<ModelParams>; 4] = [
        field!(
            ModelParams,
            m_q,
            "kg",
            Bound::positive(1e3),
            "Quadrotor mass m_Q"
        ),
        field!(
            ModelParams,
            m_l,
            "kg",
            Bound::positive(1e3),
            "Load mass m_L"
        ),
        field!(
            ModelParams,
            ell,
            "m",
            Bound::positive(100.0),
            "Cable length l"
        ),
        field!(
            ModelParams,
            g,
            "m/s2",
            Bound::positive(100.0),
            "Gravitational acceleration g (along +e3, down)"
        ),
    ];

    /// An error naming the first parameter outside its admissible range.
    pub fn validate(&self) -> Result<(), String> {
        check_fields("", &Self::FIELDS, self)
    }
}

/// Control gains of eqs (13)-(21); defaults are the paper's (Sec. VI).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Gains {
    /// `k_p` [1/s], position error in the coupling error `e = k_p e_p + e_v`. Default 1.
    pub k_p: f64,
    /// `k_2` [1/s], coupling error damping in (13). Default 1.
    pub k_2: f64,
    /// `k_n` [1/s], cable direction error in `ω_d`. Default 2.
    pub k_n: f64,
    /// `k_ω` [1/s], cable rate error in `τ_x`. Default 2.
    pub k_omega: f64,
    /// `k_ψ` [1/s], yaw error in (21). Default 2.
    pub k_psi: f64,
    /// `k_ωQ` [1/s], thrust direction error in (21). Default 4.
    pub k_omega_q: f64,
    /// `k_L` [1/s], load UDE filter bandwidth `G_L(s) = k_L/(s + k_L)`. 0 turns the UDE off. Default 10.
    pub k_l: f64,
    /// `k_C` [1/s], cable UDE filter bandwidth `G_C(s) = k_C/(s + k_C)`. 0 turns the UDE off. Default 10.
    pub k_c: f64,
    /// `k_X` [1/s], bandwidth of the filter that gives the disturbance-aware derivative model its
    /// load constant `c_L` (docs/control-law.md §4.3; used with `derivatives = disturbance-aware`). 0 makes
    /// that model the disturbance-free one. Default 10 (= `k_L`'s default).
    pub k_x: f64,
    /// `k_Y` [1/s], the same for the cable constant `c_C` (docs/control-law.md §4.3). Default 10 (= `k_C`'s).
    pub k_y: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Gains {
            k_p: 1.0,
            k_2: 1.0,
            k_n: 2.0,
            k_omega: 2.0,
            k_psi: 2.0,
            k_omega_q: 4.0,
            k_l: 10.0,
            k_c: 10.0,
            k_x: 10.0,
            k_y: 10.0,
        }
    }
}

/// Largest admissible UDE-law gain [1/s] (a bandwidth far above any physical loop).
const GAIN_MAX: f64 = 1e4;

impl Gains {
    pub const FIELDS: [Field<Gains>; 10] = [
        field!(
            Gains,
            k_p,
            "1/s",
            Bound::non_negative(GAIN_MAX),
            "Position gain k_p in e = k_p e_p + e_v"
        ),
        field!(
            Gains,
            k_2,
            "1/s",
            Bound::non_negative(GAIN_MAX),
            "Coupling error gain k_2, eq (13)"
        ),
        field!(
            Gains,
            k_n,
            "1/s",
            Bound::non_negative(GAIN_MAX),
            "Cable direction gain k_n"
        ),
        field!(
            Gains,
            k_omega,
            "1/s",
            Bound::non_negative(GAIN_MAX),
            "Cable rate gain k_omega"
        ),
        field!(
            Gains,
            k_psi,
            "1/s",
            Bound::non_negative(GAIN_MAX),
            "Yaw gain k_psi, eq (21)"
        ),
        field!(
            Gains,
            k_omega_q,
            "1/s",
            Bound::non_negative(GAIN_MAX),
            "Thrust direction gain k_omegaQ, eq (21)"
        ),
        field!(
            Gains,
            k_l,
            "1/s",
            Bound::non_negative(GAIN_MAX),
            "Load UDE bandwidth k_L, eq (14) (0 turns it off)"
        ),
        field!(
            Gains,
            k_c,
            "1/s",
            Bound::non_negative(GAIN_MAX),
            "Cable UDE bandwidth k_C (0 turns it off)"
        ),
        field!(
            Gains,
            k_x,
            "1/s",
            Bound::non_negative(GAIN_MAX),
            "Bandwidth k_X of the filter for the disturbance-aware model's load constant c_L (docs/control-law.md)"
        ),
        field!(
            Gains,
            k_y,
            "1/s",
            Bound::non_negative(GAIN_MAX),
            "Bandwidth k_Y of the filter for the disturbance-aware model's cable constant c_C (docs/control-law.md)"
        ),
    ];

    /// An error naming the first gain outside its admissible range.
    pub fn validate(&self) -> Result<(), String> {
        check_fields("gain ", &Self::FIELDS, self)
    }
}

/// The coefficient of `n_d` in `W` (docs/control-law.md §3, misprint 5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum CableFeedforward {
    /// Coefficient 1, as the Lyapunov derivative (17) implies. Default.
    #[default]
    Unit,
    /// Coefficient `k_n`, as (20) prints (also Lyapunov-valid).
    KN,
}

/// Along which model the controller differentiates its own signals (docs/control-law.md §4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum DerivativeModel {
    /// Exact derivatives along the closed-loop x-system (8) with the unknown part of the load and
    /// cable disturbances held at the constants `c_L`, `c_C` that two UDEs of their own estimate
    /// (bandwidths `k_X`, `k_Y`), UDE states propagated (docs/control-law.md §4.3). Default: under a steady
    /// disturbance the estimates then equal it and `n = n_d`.
    #[default]
    DisturbanceAware,
    /// Exact derivatives along the disturbance-free closed-loop model (`c_L = c_C = 0`), UDE
    /// states propagated (docs/control-law.md §4.2). Identical to `disturbance-aware` without disturbance.
    #[serde(alias = "closed-loop")]
    DisturbanceFree,
    /// The paper's definition: nominal part with estimation errors zero (`ė_v = -w`, `Δ̂`
    /// frozen). Unstable at the paper's gains; kept to show it.
    PaperNominal,
    /// `Ḟ_xd`, `ω̇_d`, `ṙ_d` by numerically differentiating the sampled signals, as the paper
    /// says [29] does: a backward difference per sample, low-passed at
    /// `LawOptions::numdiff_cutoff_hz`. The baseline `ude-numdiff`.
    Numerical,
}

impl Choice for DerivativeModel {
    const WHAT: &'static str = "derivative model";
    /// In the order of the FMU's `options.derivatives` values.
    const ALL: &'static [Self] = &[
        DerivativeModel::DisturbanceAware,
        DerivativeModel::PaperNominal,
        DerivativeModel::Numerical,
        DerivativeModel::DisturbanceFree,
    ];
    fn name(self) -> &'static str {
        match self {
            DerivativeModel::DisturbanceAware => "disturbance-aware",
            DerivativeModel::DisturbanceFree => "disturbance-free",
            DerivativeModel::PaperNominal => "paper-nominal",
            DerivativeModel::Numerical => "numerical",
        }
    }
    fn help(self) -> &'static str {
        match self {
            DerivativeModel::DisturbanceAware => {
                "exact derivatives along the disturbance-aware closed-loop model (filters gains.k_x, gains.k_y)"
            }
            DerivativeModel::DisturbanceFree => {
                "exact derivatives along the disturbance-free closed-loop model"
            }
            DerivativeModel::PaperNominal => {
                "the paper's nominal definition (unstable, for comparison)"
            }
            DerivativeModel::Numerical => {
                "backward differences low-passed at options.numdiff_cutoff_hz (the ude-numdiff baseline)"
            }
        }
    }
}
choice_conversions!(DerivativeModel);

impl Choice for CableFeedforward {
    const WHAT: &'static str = "cable feedforward";
    const ALL: &'static [Self] = &[CableFeedforward::Unit, CableFeedforward::KN];
    fn name(self) -> &'static str {
        match self {
            CableFeedforward::Unit => "unit",
            CableFeedforward::KN => "k-n",
        }
    }
    fn help(self) -> &'static str {
        match self {
            CableFeedforward::Unit => {
                "coefficient 1 of n_d in W, as the Lyapunov derivative (17) implies"
            }
            CableFeedforward::KN => "coefficient k_n of n_d in W, as (20) prints",
        }
    }
}
choice_conversions!(CableFeedforward);

/// How the law's bandwidths follow the loop's declared actuation delay (docs/control-law.md §8).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum GainSchedule {
    /// The inner loops' gains ([`Gains::scaled`]) scaled by `s = min(1, τ_ref/(h/2 + τ_a + L + Δ))`
    /// (`L` the declared measurement latency, `Δ` the delay reserve, both 0 by default), with `h` the declared
    /// control period, `τ_a` the declared actuator lag and `τ_ref` = [`SCHEDULE_TAU_REF_S`]: the
    /// bandwidths shrink as the delay the law cannot see grows. Default.
    #[default]
    ActuationDelay,
    /// The gains as given, whatever the loop.
    Fixed,
}

/// `τ_ref` [s] of [`GainSchedule::ActuationDelay`]: the largest for which every UDE bandwidth
/// keeps a gain margin of at least 2 over the grid of control periods 1-20 ms and motor lags
/// 10-50 ms that `qsls stability` was run on (docs/control-law.md §8).
pub const SCHEDULE_TAU_REF_S: f64 = 0.017;

/// `τ_ref` [s] of [`GainSchedule::ActuationDelay`] when the law predicts its attitude
/// ([`AttitudePrediction::RateLoop`]): the largest for which every UDE bandwidth keeps a gain
/// margin of at least 2 over the same grid with the predictor (docs/control-law.md §12).
pub const SCHEDULE_TAU_REF_PREDICTED_S: f64 = 0.040;

/// Whether the law sees the measured attitude or the attitude its held body-rate commands will
/// reach through the airframe's rate loop and motors (docs/control-law.md §12).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum AttitudePrediction {
    /// The measured attitude turned by the rotation still owed by the rate loop (gains
    /// `options.rate_loop_gains`) and the motors (`options.actuator_lag_s`): `R exp(S(θ))`,
    /// `θ = (Ω̂ + τ_a Ω̂̇)/K`. Inactive where no rate loop is declared. Default.
    #[default]
    RateLoop,
    /// The measured attitude.
    Off,
}

impl Choice for AttitudePrediction {
    const WHAT: &'static str = "attitude prediction";
    const ALL: &'static [Self] = &[AttitudePrediction::RateLoop, AttitudePrediction::Off];
    fn name(self) -> &'static str {
        match self {
            AttitudePrediction::RateLoop => "rate-loop",
            AttitudePrediction::Off => "off",
        }
    }
    fn help(self) -> &'static str {
        match self {
            AttitudePrediction::RateLoop => {
                "the measured attitude turned by the rotation the declared rate loop and motors still owe the held commands"
            }
            AttitudePrediction::Off => "the measured attitude",
        }
    }
}
choice_conversions!(AttitudePrediction);

/// Which velocities the law uses where a motion-capture loop's velocity filter is declared
/// (docs/control-law.md §13).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum VelocityEstimate {
    /// The law's own observer: the declared filter (`options.velocity_cutoff_hz`) run on the
    /// measured positions with the law's estimated accelerations, which shows the velocities
    /// without the filter's lag; a jump it takes (a strike) is a jump of the state, kept out of
    /// the UDEs' inputs. Inactive where no filter is declared (true velocities). Default.
    #[default]
    Observer,
    /// The measured velocities as they come.
    Measured,
    /// The observer, with the jumps it takes fed to the UDEs as a disturbance (the default
    /// before docs/control-law.md §13, strikes).
    ObserverJumpsInUdes,
}

impl Choice for VelocityEstimate {
    const WHAT: &'static str = "velocity estimate";
    const ALL: &'static [Self] = &[
        VelocityEstimate::Observer,
        VelocityEstimate::Measured,
        VelocityEstimate::ObserverJumpsInUdes,
    ];
    fn name(self) -> &'static str {
        match self {
            VelocityEstimate::Observer => "observer",
            VelocityEstimate::Measured => "measured",
            VelocityEstimate::ObserverJumpsInUdes => "observer-jumps-in-udes",
        }
    }
    fn help(self) -> &'static str {
        match self {
            VelocityEstimate::Observer => {
                "the declared velocity filter run on the measured positions with the law's estimated accelerations (no filter lag); its jumps (strikes) kept out of the UDEs"
            }
            VelocityEstimate::Measured => "the measured velocities",
            VelocityEstimate::ObserverJumpsInUdes => {
                "the observer, its jumps fed to the UDEs as a disturbance"
            }
        }
    }
}
choice_conversions!(VelocityEstimate);

impl LoadMassSource {
    /// Whether the law estimates the load mass online.
    pub fn is_estimated(self) -> bool {
        self != LoadMassSource::Told
    }
}

impl Choice for GainSchedule {
    const WHAT: &'static str = "gain schedule";
    const ALL: &'static [Self] = &[GainSchedule::ActuationDelay, GainSchedule::Fixed];
    fn name(self) -> &'static str {
        match self {
            GainSchedule::ActuationDelay => "actuation-delay",
            GainSchedule::Fixed => "fixed",
        }
    }
    fn help(self) -> &'static str {
        match self {
            GainSchedule::ActuationDelay => {
                "the inner loops' gains scaled by min(1, tau_ref/(h/2 + tau_a)) from the declared control period and actuator lag"
            }
            GainSchedule::Fixed => "the gains as given",
        }
    }
}
choice_conversions!(GainSchedule);

/// Which cable length the law uses (docs/control-law.md §9).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum CableLengthSource {
    /// `‖p_Q - p_L‖` from the measured positions, filtered (`controller::estimators`), once it
    /// has seen 0.2 s of plausible samples; the told `ℓ` before that and when the samples stop
    /// being plausible for 1 s. Default.
    #[default]
    Measured,
    /// The told `model.ell` throughout.
    Told,
}

impl Choice for CableLengthSource {
    const WHAT: &'static str = "cable length source";
    const ALL: &'static [Self] = &[CableLengthSource::Measured, CableLengthSource::Told];
    fn name(self) -> &'static str {
        match self {
            CableLengthSource::Measured => "measured",
            CableLengthSource::Told => "told",
        }
    }
    fn help(self) -> &'static str {
        match self {
            CableLengthSource::Measured => {
                "the filtered distance between the measured positions, the told length as start and fallback"
            }
            CableLengthSource::Told => "the told model.ell throughout",
        }
    }
}
choice_conversions!(CableLengthSource);

/// Which load mass the law uses (docs/control-law.md §10).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum LoadMassSource {
    /// Estimated online from the measured motion and the delivered thrust
    /// (`controller::estimators::LoadMassEstimate`), from the told `model.m_l`; each change of
    /// the estimate handed over to the load's two UDEs, so that the command does not jump with
    /// it (docs/control-law.md §10). Default.
    #[default]
    Estimated,
    /// The told `model.m_l` throughout.
    Told,
    /// Estimated, without the handover (the default before docs/control-law.md §10's handover).
    EstimatedNoHandover,
}

impl Choice for LoadMassSource {
    const WHAT: &'static str = "load mass source";
    const ALL: &'static [Self] = &[
        LoadMassSource::Estimated,
        LoadMassSource::Told,
        LoadMassSource::EstimatedNoHandover,
    ];
    fn name(self) -> &'static str {
        match self {
            LoadMassSource::Estimated => "estimated",
            LoadMassSource::Told => "told",
            LoadMassSource::EstimatedNoHandover => "estimated-no-handover",
        }
    }
    fn help(self) -> &'static str {
        match self {
            LoadMassSource::Estimated => {
                "estimated online from the measured motion and the delivered thrust, from the told model.m_l, each change handed over to the load UDEs"
            }
            LoadMassSource::Told => "the told model.m_l throughout",
            LoadMassSource::EstimatedNoHandover => {
                "estimated online, without handing its changes over to the load UDEs"
            }
        }
    }
}
choice_conversions!(LoadMassSource);

/// Variants of the law that the paper's text leaves open or prints differently.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LawOptions {
    pub cable_feedforward: CableFeedforward,
    pub derivatives: DerivativeModel,
    /// Cut-off of the first-order low-pass on each numerical derivative [Hz] (with
    /// `derivatives = numerical`). Default 5: with the differentiators started from their first samples, it flies `hover`,
    /// `sim-lissajous` and `sim-lissajous-nodist`, which 10 and 20 Hz do not (docs/validation.md).
    pub numdiff_cutoff_hz: f64,
    /// How the gains follow the declared actuation delay. Default `actuation-delay`.
    pub gain_schedule: GainSchedule,
    /// Which cable length the law uses. Default `measured`.
    pub cable_length: CableLengthSource,
    /// Which load mass the law uses. Default `estimated`.
    pub load_mass: LoadMassSource,
    /// The control period `h` the law is declared to run at [s]. `null` (default): in a
    /// scenario, the scenario's `control_period_s`; elsewhere 0.
    pub control_period_s: Option<f64>,
    /// The actuators' lag `τ_a` the law is declared to fly with [s] (the motors' first-order time
    /// constant). `null` (default): in a scenario, its rigid plant's
    /// `plant.airframe.motor_time_constant` (0 on the analytic plant); elsewhere 0.
    pub actuator_lag_s: Option<f64>,
    /// The cut-off of the first-order low-pass through which the law's velocities are estimated
    /// from positions differenced over one sample [Hz] (a motion-capture loop), or 0 for true
    /// velocities; the load-mass estimate models it. `null` (default): in a scenario, its
    /// `sensing.velocity_cutoff_hz` with motion capture on, else 0; elsewhere 0.
    pub velocity_cutoff_hz: Option<f64>,
    /// Which attitude the law sees. Default `rate-loop` (the predicted one).
    pub attitude_prediction: AttitudePrediction,
    /// Which velocities the law uses under a declared velocity filter. Default `observer`.
    pub velocity_estimate: VelocityEstimate,
    /// The velocity observer's jump threshold `θ` [m] (docs/control-law.md §13): an innovation
    /// `i` whose distance over the sample `|i| h` is beyond `θ` is taken in with a larger gain,
    /// beyond `2θ` whole (a strike the law's model cannot predict); 0: always at the filter's
    /// own rate. Default 0.003, about four times the norm of the innovation's noise with a
    /// 0.3 mm motion capture (`√6 · 0.3` mm), at any sample rate.
    pub velocity_jump_m: f64,
    /// The velocity observer's own cut-off `f_o` [Hz] (docs/control-law.md §13): its gain is
    /// `β = 1 - e^{-2π f_o h}`; 0 takes the declared filter's `options.velocity_cutoff_hz`, with
    /// which the observer is exactly the measured velocity plus what the filter still owes it.
    /// Default 10: below the filter's 15 Hz, since the lag the lower gain would add is the
    /// modelled acceleration's, which the observer predicts.
    pub velocity_observer_hz: f64,
    /// The airframe's body-rate loop gains `K` the law is declared to fly with [1/s]
    /// (`Ω̇ = K(ω_Q - Ω)` before the motors), `[0, 0, 0]` for none (body rates as commanded).
    /// `null` (default): in a scenario, its rigid plant's `plant.rate_loop.gains` (none on the
    /// analytic plant); elsewhere none.
    pub rate_loop_gains: Option<[f64; 3]>,
    /// The age of the measurements when the law gets them plus the command link's delay, that
    /// the law is declared to fly with [s] (a motion-capture pipeline's end-to-end latency; the
    /// gain schedule counts it, docs/realism.md). `null` (default): 0.
    pub measurement_latency_s: Option<f64>,
    /// Delay the law is not told of that the gain schedule keeps margin for [s] (docs/realism.md:
    /// 25 ms keeps every lab draw flying). `null` (default): 0.
    pub delay_reserve_s: Option<f64>,
}

impl Default for LawOptions {
    fn default() -> Self {
        LawOptions {
            cable_feedforward: CableFeedforward::Unit,
            derivatives: DerivativeModel::DisturbanceAware,
            numdiff_cutoff_hz: 5.0,
            gain_schedule: GainSchedule::ActuationDelay,
            cable_length: CableLengthSource::Measured,
            load_mass: LoadMassSource::Estimated,
            control_period_s: None,
            actuator_lag_s: None,
            velocity_cutoff_hz: None,
            attitude_prediction: AttitudePrediction::RateLoop,
            velocity_estimate: VelocityEstimate::Observer,
            velocity_jump_m: 0.003,
            velocity_observer_hz: 10.0,
            rate_loop_gains: None,
            measurement_latency_s: None,
            delay_reserve_s: None,
        }
    }
}

/// Everything the UDE controller is configured with.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct UdeParams {
    /// The masses, cable length and gravity the controller believes.
    pub model: ModelParams,
    pub gains: Gains,
    pub options: LawOptions,
    /// Desired yaw `ψ_d` [rad]. Default 0.
    pub yaw_d: f64,
}

impl LawOptions {
    /// What the law is declared to fly with that the FMU sets (its control period is the FMU's
    /// own `control_period`): the actuator lag and the velocity filter, `null` read as 0.
    pub const DECLARED: [Field<LawOptions>; 9] = [
        Field {
            name: "actuator_lag_s",
            unit: "s",
            bound: Bound::non_negative(10.0),
            doc: "Declared first-order lag of the motors (the gain schedule and the load-mass estimate use it)",
            get: |o| o.actuator_lag_s.unwrap_or(0.0),
            set: |o, v| o.actuator_lag_s = Some(v),
        },
        Field {
            name: "velocity_cutoff_hz",
            unit: "Hz",
            bound: Bound::non_negative(1e6),
            doc: "Declared cut-off of the first-order low-pass the measured velocities come through (0: true velocities)",
            get: |o| o.velocity_cutoff_hz.unwrap_or(0.0),
            set: |o, v| o.velocity_cutoff_hz = Some(v),
        },
        Field {
            name: "rate_loop_gain_x",
            unit: "1/s",
            bound: Bound::non_negative(1e4),
            doc: "Declared body-rate loop gain about body x (0: body rates as commanded; the attitude prediction uses it)",
            get: |o| o.rate_loop_gains.map_or(0.0, |k| k[0]),
            set: |o, v| o.rate_loop_gains.get_or_insert([0.0; 3])[0] = v,
        },
        Field {
            name: "rate_loop_gain_y",
            unit: "1/s",
            bound: Bound::non_negative(1e4),
            doc: "Declared body-rate loop gain about body y (0: body rates as commanded)",
            get: |o| o.rate_loop_gains.map_or(0.0, |k| k[1]),
            set: |o, v| o.rate_loop_gains.get_or_insert([0.0; 3])[1] = v,
        },
        Field {
            name: "rate_loop_gain_z",
            unit: "1/s",
            bound: Bound::non_negative(1e4),
            doc: "Declared body-rate loop gain about body z (0: body rates as commanded)",
            get: |o| o.rate_loop_gains.map_or(0.0, |k| k[2]),
            set: |o, v| o.rate_loop_gains.get_or_insert([0.0; 3])[2] = v,
        },
        Field {
            name: "measurement_latency_s",
            unit: "s",
            bound: Bound::non_negative(10.0),
            doc: "Declared end-to-end latency of the measurements and the command link (the gain schedule counts it)",
            get: |o| o.measurement_latency_s.unwrap_or(0.0),
            set: |o, v| o.measurement_latency_s = Some(v),
        },
        Field {
            name: "delay_reserve_s",
            unit: "s",
            bound: Bound::non_negative(10.0),
            doc: "Unmodelled delay the gain schedule keeps margin for",
            get: |o| o.delay_reserve_s.unwrap_or(0.0),
            set: |o, v| o.delay_reserve_s = Some(v),
        },
        Field {
            name: "velocity_jump_m",
            unit: "m",
            bound: Bound::non_negative(10.0),
            doc: "The velocity observer's jump threshold: an innovation whose distance over a sample is beyond it is taken in faster, beyond twice it whole (0: always at the filter's rate)",
            get: |o| o.velocity_jump_m,
            set: |o, v| o.velocity_jump_m = v,
        },
        Field {
            name: "velocity_observer_hz",
            unit: "Hz",
            bound: Bound::non_negative(1e6),
            doc: "The velocity observer's own cut-off (0: the declared filter's, which makes it the measured velocity plus the filter's lag)",
            get: |o| o.velocity_observer_hz,
            set: |o, v| o.velocity_observer_hz = v,
        },
    ];

    pub const FIELDS: [Field<LawOptions>; 1] = [field!(
        LawOptions,
        numdiff_cutoff_hz,
        "Hz",
        Bound::positive(1e6),
        "Cut-off of the first-order low-pass on each numerical derivative (options.derivatives = numerical)"
    )];

    pub fn validate(&self) -> Result<(), String> {
        check_fields("", &Self::FIELDS, self)?;
        // the declared lag and filter through their FMU fields (`null` reads as 0, admissible)
        check_fields("", &Self::DECLARED, self)?;
        if let Some(k) = self.rate_loop_gains
            && k.iter().any(|&g| g > 0.0)
            && k.iter().any(|&g| g <= 0.0)
        {
            return Err(format!(
                "rate_loop_gains = {k:?}: all three positive, or all zero (no rate loop)"
            ));
        }
        match self.control_period_s {
            Some(v) => Bound::non_negative(10.0).check("control_period_s", "s", v),
            None => Ok(()),
        }
    }

    /// The rate loop gains the attitude prediction models, where it is on and a rate loop is
    /// declared (docs/control-law.md §12).
    pub fn predictor_gains(&self) -> Option<[f64; 3]> {
        match (self.attitude_prediction, self.rate_loop_gains) {
            (AttitudePrediction::RateLoop, Some(k)) if k.iter().all(|&g| g > 0.0) => Some(k),
            _ => None,
        }
    }

    /// Whether the jumps the velocity observer takes are kept out of the UDEs' inputs
    /// (docs/control-law.md §13, strikes).
    pub fn jumps_out_of_udes(&self) -> bool {
        self.velocity_estimate == VelocityEstimate::Observer
    }

    /// The velocity observer's cut-off [Hz] where the law runs it (a velocity filter is
    /// declared; docs/control-law.md §13).
    pub fn observer_cutoff_hz(&self) -> Option<f64> {
        match (self.velocity_estimate, self.velocity_cutoff_hz) {
            (VelocityEstimate::Observer | VelocityEstimate::ObserverJumpsInUdes, Some(f))
                if f > 0.0 =>
            {
                Some(if self.velocity_observer_hz > 0.0 {
                    self.velocity_observer_hz
                } else {
                    f
                })
            }
            _ => None,
        }
    }

    /// The factor the inner loops' gains are scaled by ([`GainSchedule`], [`Gains::scaled`]).
    pub fn schedule_scale(&self) -> f64 {
        match self.gain_schedule {
            GainSchedule::Fixed => 1.0,
            GainSchedule::ActuationDelay => {
                let delay = self.control_period_s.unwrap_or(0.0) / 2.0
                    + self.actuator_lag_s.unwrap_or(0.0)
                    + self.measurement_latency_s.unwrap_or(0.0)
                    + self.delay_reserve_s.unwrap_or(0.0);
                let tau_ref = if self.predictor_gains().is_some() {
                    SCHEDULE_TAU_REF_PREDICTED_S
                } else {
                    SCHEDULE_TAU_REF_S
                };
                if delay > tau_ref {
                    tau_ref / delay
                } else {
                    1.0
                }
            }
        }
    }
}

impl Gains {
    /// The gains of the inner loops times `s`: the cable loop's `k_n`, `k_ω`, the thrust
    /// direction's `k_ωQ` and the four UDE bandwidths. The load loop's `k_p`, `k_2` (1 1/s, far
    /// below any actuation delay's reach) and the yaw gain `k_ψ` are left as they are.
    pub fn scaled(&self, s: f64) -> Gains {
        Gains {
            k_p: self.k_p,
            k_2: self.k_2,
            k_n: self.k_n * s,
            k_omega: self.k_omega * s,
            k_psi: self.k_psi,
            k_omega_q: self.k_omega_q * s,
            k_l: self.k_l * s,
            k_c: self.k_c * s,
            k_x: self.k_x * s,
            k_y: self.k_y * s,
        }
    }
}

impl UdeParams {
    /// The gains the law flies with: [`UdeParams::gains`] as [`LawOptions::gain_schedule`] scales
    /// them.
    pub fn gains_in_use(&self) -> Gains {
        self.gains.scaled(self.options.schedule_scale())
    }

    pub fn validate(&self) -> Result<(), String> {
        self.model.validate()?;
        self.gains.validate()?;
        self.options.validate()?;
        Bound::FINITE.check("yaw_d", "rad", self.yaw_d)
    }
}
