//! The flights behind `qsls.gym` (`docs/python.md`, "Gymnasium"): `N` closed loops of one
//! scenario ([`qsls::runner::ClosedLoop`], the loop `qsls run` flies), stepped one control period
//! at a time, all of them in parallel (rayon) with the GIL released.
//!
//! One step: the action (4 numbers in `[-1, 1]`) becomes the command held over the control
//! period ([`ActionMode`]), the plant flies it with the scenario's disturbances, and the sensor
//! (true state or motion capture, as the scenario says) gives the next observation:
//!
//! | index | what (the sensor's view, paper frame `e3` down) | unit |
//! |---|---|---|
//! | 0-2 | load position error `p_L − p_d` | m |
//! | 3-5 | load velocity error `v_L − ṗ_d` | m/s |
//! | 6-8 | cable direction `n = (p_Q − p_L)/‖p_Q − p_L‖` (eq 2) | 1 |
//! | 9-11 | cable rate `ω = n × ṅ` | rad/s |
//! | 12-20 | attitude `R` (body to inertial), row by row | 1 |
//! | 21-23 | quadrotor velocity `v_Q` | m/s |
//! | 24-… | the next `preview` reference points `p_d(t + j·preview_dt) − p_L`, j = 1…preview | m |
//!
//! Reward: `−‖p_L − p_d‖` (true state, metres) `− action_penalty·‖a‖²`. Terminated when the load
//! error passes the scenario's `divergence_bound_m` or the state stops being finite; truncated
//! at the scenario's duration.

use controller::trajectory::TrajectoryPoint;
use controller::{Command, Measurement};
use nalgebra::Vector3;
use qsls::runner::{ClosedLoop, Sample};
use qsls::scenario::Scenario;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Uniform};
use rayon::prelude::*;

/// Numbers in an observation before the preview points.
pub const OBS_BASE: usize = 24;
/// Numbers in an action.
pub const ACTION_LEN: usize = 4;

/// What an action means.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ActionMode {
    /// Collective thrust and body rates: `T = T_hover (1 + thrust_scale a₀)`,
    /// `ω_Q = rate_scale (a₁, a₂, a₃)` [rad/s, body frame]; `T_hover = (m_Q + m_L) g` of the
    /// model the controller is told.
    Ctbr,
    /// Added to the scenario's law (the UDE law by default): `T = T_law + residual_thrust
    /// T_hover a₀`, `ω_Q = ω_law + residual_rate (a₁, a₂, a₃)`. A zero action flies the law.
    Residual,
}

impl ActionMode {
    pub fn from_name(name: &str) -> Result<Self, String> {
        match name {
            "ctbr" => Ok(ActionMode::Ctbr),
            "residual" => Ok(ActionMode::Residual),
            _ => Err(format!(
                "action mode '{name}' is not one of: ctbr, residual"
            )),
        }
    }
}

/// The environment's parameters (defaults in `qsls.gym`'s docstrings and `docs/python.md`).
#[derive(Clone, Debug)]
pub struct EnvOptions {
    pub mode: ActionMode,
    /// Reference points ahead in the observation, and their spacing [s].
    pub preview: usize,
    pub preview_dt_s: f64,
    /// `ctbr`: thrust range as a fraction of hover thrust, body-rate range [rad/s].
    pub thrust_scale: f64,
    pub rate_scale: f64,
    /// `residual`: the same for the residual.
    pub residual_thrust: f64,
    pub residual_rate: f64,
    /// Weight of `‖a‖²` in the reward.
    pub action_penalty: f64,
    /// Each reset moves the whole system (load and quadrotor) by a uniform draw in
    /// `[−s, s]` per axis [m]; 0 keeps the scenario's initial state.
    pub initial_spread_m: f64,
}

impl EnvOptions {
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("preview_dt", self.preview_dt_s),
            ("thrust_scale", self.thrust_scale),
            ("rate_scale", self.rate_scale),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} must be a positive finite number, got {v}"));
            }
        }
        let non_negative = [
            ("residual_thrust", self.residual_thrust),
            ("residual_rate", self.residual_rate),
            ("action_penalty", self.action_penalty),
            ("initial_spread", self.initial_spread_m),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} must be a finite number >= 0, got {v}"));
            }
        }
        if self.preview > 100 {
            return Err(format!(
                "preview must be at most 100 points, got {}",
                self.preview
            ));
        }
        if self.initial_spread_m > 10.0 {
            return Err(format!(
                "initial_spread must be at most 10 m, got {}",
                self.initial_spread_m
            ));
        }
        Ok(())
    }

    pub fn obs_len(&self) -> usize {
        OBS_BASE + 3 * self.preview
    }
}

/// The scenario's own seeds for the first episode, a seeded draw for every later one.
const SENSOR_SEED_OFFSET: u64 = 0x9E37_79B9_7F4A_7C15;

/// One environment: a closed loop, where it is, and what its last observation gave.
struct Flight {
    cl: ClosedLoop,
    /// Control steps flown, and the episode's length in control steps.
    k: usize,
    steps: usize,
    substeps: usize,
    /// The law's command at the last observation (`residual` mode) and that instant's sample.
    law_command: Command,
    sample: Sample,
    obs: Vec<f64>,
    /// Draws the seeds of the next episodes.
    seeds: ChaCha8Rng,
    /// The next reset flies the scenario's own seeds (`qsls run`'s flight).
    scenario_seeds: bool,
    done: bool,
}

/// What one step of one environment returns.
#[derive(Clone, Copy, Debug, Default)]
pub struct StepResult {
    pub reward: f64,
    pub terminated: bool,
    pub truncated: bool,
}

/// `N` environments of one scenario.
pub struct Flights {
    scenario: Scenario,
    options: EnvOptions,
    flights: Vec<Flight>,
}

impl Flights {
    pub fn new(scenario: Scenario, options: EnvOptions, num_envs: usize) -> Result<Self, String> {
        options.validate()?;
        if num_envs == 0 || num_envs > 65_536 {
            return Err(format!("num_envs must be 1 to 65536, got {num_envs}"));
        }
        if options.mode == ActionMode::Ctbr && scenario.controller.model.m_q <= 0.0 {
            return Err("the controller's model needs m_q > 0 for the hover thrust".into());
        }
        let base = scenario.disturbance.seed;
        let flights = (0..num_envs)
            .map(|i| {
                let mut f = Flight::build(&scenario, &options, None)?;
                f.seeds = ChaCha8Rng::seed_from_u64(base.wrapping_add(i as u64));
                f.scenario_seeds = i == 0;
                Ok(f)
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok(Flights {
            scenario,
            options,
            flights,
        })
    }

    pub fn num_envs(&self) -> usize {
        self.flights.len()
    }

    pub fn options(&self) -> &EnvOptions {
        &self.options
    }

    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Reset every environment: `seeds[i]` reseeds environment `i` (its episodes then draw
    /// their noise seeds from it), `None` continues its sequence. Observations in `obs`
    /// (`N × obs_len`, row-major).
    pub fn reset(&mut self, seeds: &[Option<u64>], obs: &mut [f64]) -> Result<(), String> {
        let (scenario, options) = (&self.scenario, &self.options);
        let n = self.options.obs_len();
        self.flights
            .par_iter_mut()
            .zip(obs.par_chunks_mut(n))
            .zip(seeds.par_iter())
            .try_for_each(|((f, o), seed)| {
                if let Some(s) = seed {
                    f.seeds = ChaCha8Rng::seed_from_u64(*s);
                    f.scenario_seeds = false;
                }
                f.restart(scenario, options)?;
                o.copy_from_slice(&f.obs);
                Ok(())
            })
    }

    /// One control period of every environment. With `autoreset`, an environment that ended at
    /// the previous step is reset instead of stepped (Gymnasium's next-step autoreset): its
    /// observation is the new episode's first, its reward 0, neither flag set.
    pub fn step(
        &mut self,
        actions: &[f64],
        autoreset: bool,
        obs: &mut [f64],
        out: &mut [StepResult],
    ) -> Result<(), String> {
        if let Some(i) = actions.iter().position(|a| !a.is_finite()) {
            return Err(format!(
                "action of environment {} is not finite: {:?}",
                i / ACTION_LEN,
                &actions[i / ACTION_LEN * ACTION_LEN..(i / ACTION_LEN + 1) * ACTION_LEN]
            ));
        }
        let (scenario, options) = (&self.scenario, &self.options);
        let n = options.obs_len();
        self.flights
            .par_iter_mut()
            .zip(actions.par_chunks(ACTION_LEN))
            .zip(obs.par_chunks_mut(n))
            .zip(out.par_iter_mut())
            .try_for_each(|(((f, a), o), r)| {
                if f.done {
                    if !autoreset {
                        return Err("step after the episode ended: call reset first".to_string());
                    }
                    f.restart(scenario, options)?;
                    *r = StepResult::default();
                } else {
                    let a: [f64; ACTION_LEN] = std::array::from_fn(|j| a[j].clamp(-1.0, 1.0));
                    *r = f.step(&a, scenario, options);
                }
                o.copy_from_slice(&f.obs);
                Ok(())
            })
    }

    /// The time [s] and the true load error [m] of each environment now.
    pub fn status(&self) -> Vec<(f64, f64)> {
        self.flights
            .iter()
            .map(|f| (f.sample.t, f.sample.load_error))
            .collect()
    }

    /// The law's command at each environment's last observation (`residual` mode; zeros in
    /// `ctbr` mode, which does not run the law).
    pub fn law_commands(&self) -> Vec<Command> {
        self.flights.iter().map(|f| f.law_command).collect()
    }
}

impl Flight {
    /// A flight of `scenario` at its initial state; `seeds`: the noise seeds
    /// `(disturbance, sensing)` and the initial offset, or the scenario's own.
    fn build(
        scenario: &Scenario,
        options: &EnvOptions,
        draw: Option<&mut ChaCha8Rng>,
    ) -> Result<Flight, String> {
        let mut s = scenario.clone();
        if let Some(rng) = draw {
            s.disturbance.seed = rng.next_u64();
            s.sensing.seed = rng.next_u64() ^ SENSOR_SEED_OFFSET;
            if options.initial_spread_m > 0.0 {
                let spread = options.initial_spread_m;
                let u = Uniform::new_inclusive(-spread, spread).map_err(|e| e.to_string())?;
                for x in s.initial.load_position.iter_mut() {
                    *x += u.sample(rng);
                }
            }
        }
        let cl = s.closed_loop().map_err(|e| e.to_string())?;
        let substeps = cl.substeps();
        let steps = cl.control_steps();
        let mut f = Flight {
            cl,
            k: 0,
            steps,
            substeps,
            law_command: Command::default(),
            sample: Sample::default(),
            obs: vec![0.0; options.obs_len()],
            seeds: ChaCha8Rng::seed_from_u64(0),
            scenario_seeds: false,
            done: false,
        };
        if let Err(why) = f.observe(options) {
            return Err(format!("the initial state cannot be observed: {why}"));
        }
        Ok(f)
    }

    /// A new episode: the scenario's seeds the first time (if so marked), then drawn ones.
    fn restart(&mut self, scenario: &Scenario, options: &EnvOptions) -> Result<(), String> {
        let mut seeds = self.seeds.clone();
        let fresh = if self.scenario_seeds {
            Flight::build(scenario, options, None)?
        } else {
            Flight::build(scenario, options, Some(&mut seeds))?
        };
        *self = Flight {
            seeds,
            scenario_seeds: false,
            ..fresh
        };
        Ok(())
    }

    /// The command an action means.
    fn command(&self, a: &[f64; ACTION_LEN], scenario: &Scenario, o: &EnvOptions) -> Command {
        let m = &scenario.controller.model;
        let hover = (m.m_q + m.m_l) * m.g;
        let rates = Vector3::new(a[1], a[2], a[3]);
        let c = match o.mode {
            ActionMode::Ctbr => Command {
                thrust: hover * (1.0 + o.thrust_scale * a[0]),
                body_rates: rates * o.rate_scale,
            },
            ActionMode::Residual => Command {
                thrust: self.law_command.thrust + o.residual_thrust * hover * a[0],
                body_rates: self.law_command.body_rates + rates * o.residual_rate,
            },
        };
        Command {
            thrust: c.thrust.max(0.0),
            ..c
        }
    }

    fn step(&mut self, a: &[f64; ACTION_LEN], scenario: &Scenario, o: &EnvOptions) -> StepResult {
        let command = self.command(a, scenario, o);
        let t = self.k as f64 * self.cl.config.control_period_s;
        let mut sample = self.sample;
        self.cl
            .fly_control_period(t, self.substeps, &command, &mut sample);
        self.k += 1;
        let penalty = o.action_penalty * a.iter().map(|x| x * x).sum::<f64>();
        let (error, failed) = match self.observe(o) {
            Ok(e) => (e, false),
            Err(_) => (self.cl.config.divergence_bound_m, true),
        };
        let terminated = failed || error > self.cl.config.divergence_bound_m;
        let truncated = !terminated && self.k >= self.steps;
        self.done = terminated || truncated;
        StepResult {
            reward: -error - penalty,
            terminated,
            truncated,
        }
    }

    /// Measure at the current control step: the observation, the law's command (`residual`),
    /// the log sample; returns the true load error [m].
    fn observe(&mut self, o: &EnvOptions) -> Result<f64, String> {
        let t = self.k as f64 * self.cl.config.control_period_s;
        let (m, seen, reference) = self.cl.observe(t)?;
        match o.mode {
            ActionMode::Residual => {
                let (c, s) = self.cl.command_sample(t, &m, &seen, &reference)?;
                self.law_command = c;
                self.sample = s;
            }
            ActionMode::Ctbr => {
                self.sample = Sample::observed(t, &m, &reference);
            }
        }
        self.write_obs(t, &seen, &reference, o);
        Ok(self.sample.load_error)
    }

    fn write_obs(&mut self, t: f64, seen: &Measurement, r: &TrajectoryPoint, o: &EnvOptions) {
        let (n, omega) = seen
            .cable_state()
            .unwrap_or((Vector3::zeros(), Vector3::zeros()));
        let obs = &mut self.obs;
        let mut put = |i: usize, v: &Vector3<f64>| obs[i..i + 3].copy_from_slice(v.as_slice());
        put(0, &(seen.load_position - r.p[0]));
        put(3, &(seen.load_velocity - r.p[1]));
        put(6, &n);
        put(9, &omega);
        put(21, &seen.quad_velocity);
        for j in 0..o.preview {
            let ahead = self
                .cl
                .trajectory
                .sample(t + (j + 1) as f64 * o.preview_dt_s);
            let d = ahead.p[0] - seen.load_position;
            self.obs[OBS_BASE + 3 * j..OBS_BASE + 3 * j + 3].copy_from_slice(d.as_slice());
        }
        for row in 0..3 {
            for col in 0..3 {
                self.obs[12 + 3 * row + col] = seen.attitude[(row, col)];
            }
        }
    }
}
