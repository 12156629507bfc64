//! The closed loop: the controller sampled at its control period (zero-order hold) over a plant
//! integrated at its own step, with disturbances; a log sample per control step; metrics over
//! a steady-state window.

use crate::disturbance::Disturbances;
use crate::plant::{AnyPlant, ExternalForces, Plant};
use crate::realism::RealismState;
use crate::sensing::Sensor;
use controller::math::quaternion_of_rotation;
use controller::trajectory::TrajectoryPoint;
use controller::trajectory::feasibility_p;
use controller::{Command, Controller, Diagnostics, Measurement, ModelParams, Trajectory};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Timing of a closed-loop run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunConfig {
    /// Simulated time [s].
    pub duration_s: f64,
    /// Steady-state window `[from, to]` [s] for the metrics.
    pub window_s: [f64; 2],
    /// Controller period [s] (commands held between updates).
    pub control_period_s: f64,
    /// Plant integration step [s]; the control period must be a whole multiple of it.
    pub plant_dt_s: f64,
    /// The run is stopped as diverged when `‖e_p‖` exceeds this [m].
    pub divergence_bound_m: f64,
}

/// One logged control step. Vectors in the paper's frame (`e3` down).
#[derive(Clone, Copy, Debug, Default)]
pub struct Sample {
    /// Time [s].
    pub t: f64,
    /// Reference `p_d` [m] and `ṗ_d` [m/s].
    pub p_d: Vector3<f64>,
    pub v_d: Vector3<f64>,
    /// True load and quadrotor positions [m] and load velocity [m/s].
    pub p_l: Vector3<f64>,
    pub p_q: Vector3<f64>,
    pub v_l: Vector3<f64>,
    /// True attitude `R` as a unit quaternion `[w, x, y, z]` (body to inertial, paper frame).
    pub q_quad: [f64; 4],
    /// Desired quadrotor position `p_d + ℓ n_d` [m] (ℓ as the controller believes it).
    pub p_q_desired: Vector3<f64>,
    /// True `‖p_L - p_d‖` [m] and `‖p_Q - p_Qd‖` [m] (what the controller saw is in `diagnostics`).
    pub load_error: f64,
    pub quad_error: f64,
    /// Cable angle from vertical `θ = arccos(-nᵀe3)` [deg] and cable rate `‖ω‖` [deg/s].
    pub cable_angle_deg: f64,
    pub cable_rate_deg_s: f64,
    /// Lowest cable tension over the plant steps until the next sample [N].
    pub tension: f64,
    /// Definition 1's `P(t)` of the reference (true parameters).
    pub feasibility_p: f64,
    /// The plant's true load mass [kg] and cable length [m] (what the law's estimates aim at).
    pub true_m_l: f64,
    pub true_ell: f64,
    pub command: Command,
    pub diagnostics: Diagnostics,
    /// External forces, averaged over the control step [N].
    pub forces: ExternalForces,
    /// The part of the lumped disturbances that the external forces make, from the formulas
    /// below (8) with the true masses and cable direction: `Δ_Lx ⊃ d_L/m_L - m_Q n nᵀd_L/
    /// (m_L (m_Q + m_L)) + n nᵀd_Q/(m_Q + m_L)` [m/s²], and `Δ_C = S(n)Δ_Cx ⊃ Π(n)(d_L/(m_L ℓ) -
    /// d_Q/(m_Q ℓ))` [rad/s²]. What the UDE estimates, in steady state, in those directions.
    pub delta_l_external: Vector3<f64>,
    pub delta_c_external: Vector3<f64>,
}

impl Sample {
    /// What an instant shows without a law: the reference, the true state, the load error;
    /// the tension `∞` until [`ClosedLoop::fly_control_period`] lowers it; the rest zero.
    pub fn observed(t: f64, m: &Measurement, reference: &TrajectoryPoint) -> Sample {
        Sample {
            t,
            p_d: reference.p[0],
            v_d: reference.p[1],
            p_l: m.load_position,
            p_q: m.quad_position,
            v_l: m.load_velocity,
            q_quad: quaternion_of_rotation(&m.attitude),
            load_error: (m.load_position - reference.p[0]).norm(),
            tension: f64::INFINITY,
            ..Sample::default()
        }
    }
}

/// The external-force parts of the lumped disturbances (below (8)), for the true model.
pub fn external_lumped(
    f: &ExternalForces,
    n: &Vector3<f64>,
    m: &ModelParams,
) -> (Vector3<f64>, Vector3<f64>) {
    let nn = |d: &Vector3<f64>| n * n.dot(d);
    let dl = f.load / m.m_l - nn(&f.load) * (m.m_q / (m.m_l * (m.m_q + m.m_l)))
        + nn(&f.quad) / (m.m_q + m.m_l);
    let perp = |d: &Vector3<f64>| d - nn(d);
    let dc = perp(&f.load) / (m.m_l * m.ell) - perp(&f.quad) / (m.m_q * m.ell);
    (dl, dc)
}

/// What `summary.json` holds (written by `qsls run`, read back by `qsls plot`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Summary {
    pub scenario: String,
    pub plant: String,
    pub controller: String,
    pub duration_s: f64,
    pub window_s: [f64; 2],
    /// Over the window: `‖e_p‖` of the load [m].
    pub mean_load_error_m: f64,
    pub rms_load_error_m: f64,
    pub max_load_error_m: f64,
    /// Over the window: `‖p_Q - (p_d + ℓ n_d)‖` [m].
    pub mean_quad_error_m: f64,
    pub rms_quad_error_m: f64,
    pub max_quad_error_m: f64,
    /// Over the window: lowest cable tension [N], largest cable angle [deg], largest `P(t)`.
    pub min_tension_n: f64,
    pub max_cable_angle_deg: f64,
    pub max_feasibility_p: f64,
    /// Lowest cable tension over the whole run, transient included [N].
    pub min_tension_whole_run_n: f64,
    pub diverged: bool,
    pub diverged_at_s: Option<f64>,
    pub divergence_reason: Option<String>,
    /// Control steps taken.
    pub steps: usize,
    pub wall_time_s: f64,
}

/// A finished run: the log and its summary.
#[derive(Clone, Debug)]
pub struct RunOutput {
    pub samples: Vec<Sample>,
    pub summary: Summary,
}

/// Labels for the summary.
#[derive(Clone, Debug, Default)]
pub struct RunLabels {
    pub scenario: String,
    pub plant: String,
    pub controller: String,
}

/// Everything a closed-loop run needs, owned: [`ClosedLoop::run`] flies it to the end;
/// [`ClosedLoop::control_sample`] and [`ClosedLoop::fly_control_period`] are its two halves, for
/// a caller that steps it one control period at a time (the Python gym environments).
pub struct ClosedLoop {
    pub plant: AnyPlant,
    pub controller: Box<dyn Controller>,
    pub trajectory: Box<dyn Trajectory>,
    pub disturbances: Disturbances,
    /// What the controller sees of the plant (true state, or motion capture).
    pub sensor: Sensor,
    /// The lab's imperfections between the plant and the law (none by default).
    pub realism: RealismState,
    /// True parameters (for `P(t)`).
    pub true_model: ModelParams,
    /// Cable length the controller believes (for `p_Qd = p_d + ℓ n_d`).
    pub believed_ell: f64,
    pub config: RunConfig,
    pub labels: RunLabels,
}

impl ClosedLoop {
    /// Plant steps per control period: the one place that decides it.
    pub fn substeps(&self) -> usize {
        (self.config.control_period_s / self.plant.timestep())
            .round()
            .max(1.0) as usize
    }

    /// Control steps in the run's duration.
    pub fn control_steps(&self) -> usize {
        (self.config.duration_s / self.config.control_period_s).round() as usize
    }

    /// Run to the end or to divergence: at each control sample, measure, update the controller,
    /// log, and step the plant over the control period.
    pub fn run(mut self) -> RunOutput {
        let start = Instant::now();
        let cfg = self.config;
        let substeps = self.substeps();
        let n_steps = self.control_steps();
        let mut samples = Vec::with_capacity(n_steps + 1);
        let mut diverged: Option<(f64, String)> = None;
        let mut last_tension = f64::NAN;
        for i in 0..=n_steps {
            let t = i as f64 * cfg.control_period_s;
            let (command, mut sample) = match self.control_sample(t) {
                Ok(x) => x,
                Err(why) => {
                    diverged = Some((t, why));
                    break;
                }
            };
            if sample.load_error > cfg.divergence_bound_m {
                let why = format!("load error {:.3} m above the bound", sample.load_error);
                diverged = Some((t, why));
                samples.push(sample);
                break;
            }
            if i < n_steps {
                last_tension = self.fly_control_period(t, substeps, &command, &mut sample);
            } else {
                sample.tension = last_tension;
            }
            samples.push(sample);
        }
        let summary = summarize(
            &samples,
            &cfg,
            &self.labels,
            diverged,
            start.elapsed().as_secs_f64(),
        );
        RunOutput { samples, summary }
    }

    /// The true state, what the sensor shows of it, and the reference at `t`; an error if the
    /// plant's state is not finite.
    pub fn observe(
        &mut self,
        t: f64,
    ) -> Result<(Measurement, Measurement, TrajectoryPoint), String> {
        let m = self.plant.measurement();
        if let Some(field) = m.first_non_finite() {
            return Err(format!("plant state not finite ({field})"));
        }
        let reference = self.trajectory.sample(t);
        let seen = self.sensor.measure(t, &m);
        let seen = self.realism.delayed(t, seen);
        Ok((m, seen, reference))
    }

    /// The controller's command at `t` and the log sample of that instant (its tension and
    /// forces are filled in by [`ClosedLoop::fly_control_period`]); an error says why the run
    /// stops here.
    pub fn control_sample(&mut self, t: f64) -> Result<(Command, Sample), String> {
        let (m, seen, reference) = self.observe(t)?;
        self.command_sample(t, &m, &seen, &reference)
    }

    /// [`ClosedLoop::control_sample`] for what [`ClosedLoop::observe`] gave at `t`: the true
    /// state `m`, the sensor's `seen`, the `reference`.
    pub fn command_sample(
        &mut self,
        t: f64,
        m: &Measurement,
        seen: &Measurement,
        reference: &TrajectoryPoint,
    ) -> Result<(Command, Sample), String> {
        let out = self
            .controller
            .update(t, seen, reference)
            .map_err(|e| format!("controller: {e}"))?;
        let d = &out.diagnostics;
        let p_q_desired = reference.p[0] + d.n_d * self.believed_ell;
        let sample = Sample {
            p_q_desired,
            quad_error: (m.quad_position - p_q_desired).norm(),
            cable_angle_deg: (-d.n.z).clamp(-1.0, 1.0).acos().to_degrees(),
            cable_rate_deg_s: d.omega.norm().to_degrees(),
            feasibility_p: feasibility_p(reference, &self.true_model),
            true_m_l: self.true_model.m_l,
            true_ell: self.true_model.ell,
            command: out.command,
            diagnostics: *d,
            ..Sample::observed(t, m, reference)
        };
        Ok((out.command, sample))
    }

    /// Hold `command` over `substeps` plant steps from `t`, with the disturbances; log the
    /// lowest tension, the mean forces and their lumped parts into `sample` (which needs `t`,
    /// `p_l`, `p_q` and `tension = ∞` set). Returns the tension of the last step.
    pub fn fly_control_period(
        &mut self,
        t: f64,
        substeps: usize,
        command: &Command,
        sample: &mut Sample,
    ) -> f64 {
        let dt = self.plant.timestep();
        // the cable direction at the start of the step: the state just measured
        let sample_n = (sample.p_q - sample.p_l).normalize();
        let mut last_tension = f64::NAN;
        let ideal = self.realism.cfg.is_ideal();
        if !ideal {
            self.realism.send(t, *command);
        }
        for k in 0..substeps {
            let ts = t + k as f64 * dt;
            let mut forces = self.disturbances.forces(ts, dt);
            let applied = if ideal {
                *command
            } else {
                self.realism.actuate(ts, command)
            };
            if self.realism.cfg.drag {
                // the lab's drag: against the air at all times, and the rotors' induced drag
                let now = self.plant.measurement();
                let w = self.disturbances.wind_at(ts);
                let (drag_l, drag_q) =
                    self.disturbances
                        .drag_in(&w, &now.load_velocity, &now.quad_velocity);
                forces.load += drag_l;
                forces.quad += drag_q + self.realism.rotor_drag(&now, &w);
            } else if self.disturbances.wind_at(ts) != Vector3::zeros() {
                // wind drag needs the velocities now; ask the plant only while wind blows
                let now = self.plant.measurement();
                let (drag_l, drag_q) =
                    self.disturbances
                        .drag(ts, &now.load_velocity, &now.quad_velocity);
                forces.load += drag_l;
                forces.quad += drag_q;
            }
            // the mean over the control step (an impulse inside it shows up)
            sample.forces.load += forces.load / substeps as f64;
            sample.forces.quad += forces.quad / substeps as f64;
            last_tension = self.plant.step(&applied, &forces).tension;
            sample.tension = sample.tension.min(last_tension);
        }
        (sample.delta_l_external, sample.delta_c_external) =
            external_lumped(&sample.forces, &sample_n, &self.true_model);
        last_tension
    }
}

fn summarize(
    samples: &[Sample],
    cfg: &RunConfig,
    labels: &RunLabels,
    diverged: Option<(f64, String)>,
    wall: f64,
) -> Summary {
    let [from, to] = cfg.window_s;
    let win: Vec<&Sample> = samples
        .iter()
        .filter(|s| s.t >= from && s.t <= to)
        .collect();
    let n = win.len().max(1) as f64;
    let stat = |f: &dyn Fn(&Sample) -> f64| {
        let mean = win.iter().map(|s| f(s)).sum::<f64>() / n;
        let rms = (win.iter().map(|s| f(s).powi(2)).sum::<f64>() / n).sqrt();
        let max = win.iter().map(|s| f(s)).fold(f64::NAN, f64::max);
        (mean, rms, max)
    };
    let (mean_l, rms_l, max_l) = stat(&|s| s.load_error);
    let (mean_q, rms_q, max_q) = stat(&|s| s.quad_error);
    let min_tension = win.iter().map(|s| s.tension).fold(f64::NAN, f64::min);
    let (diverged_at_s, divergence_reason) = match diverged {
        Some((t, why)) => (Some(t), Some(why)),
        None => (None, None),
    };
    let no_window = win.is_empty();
    let or_nan = |x: f64| if no_window { f64::NAN } else { x };
    Summary {
        scenario: labels.scenario.clone(),
        plant: labels.plant.clone(),
        controller: labels.controller.clone(),
        duration_s: cfg.duration_s,
        window_s: cfg.window_s,
        mean_load_error_m: or_nan(mean_l),
        rms_load_error_m: or_nan(rms_l),
        max_load_error_m: max_l,
        mean_quad_error_m: or_nan(mean_q),
        rms_quad_error_m: or_nan(rms_q),
        max_quad_error_m: max_q,
        min_tension_n: min_tension,
        max_cable_angle_deg: win
            .iter()
            .map(|s| s.cable_angle_deg)
            .fold(f64::NAN, f64::max),
        max_feasibility_p: win.iter().map(|s| s.feasibility_p).fold(f64::NAN, f64::max),
        min_tension_whole_run_n: samples.iter().map(|s| s.tension).fold(f64::NAN, f64::min),
        diverged: diverged_at_s.is_some(),
        diverged_at_s,
        divergence_reason,
        steps: samples.len(),
        wall_time_s: wall,
    }
}
