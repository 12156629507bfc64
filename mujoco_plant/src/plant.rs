//! The plant simulated by MuJoCo 3.17: physics at `VehicleParams::timestep`, the flight
//! controller (rate loop and mixer) run before every physics step, disturbances as
//! `xfrc_applied`, state reported in the paper's frame (conversion in `frame.rs` only).
//!
//! Velocities of the first-order integrators. `Euler` and `implicitfast` update the velocity
//! first and move the position with the new one (`v⁺ = v + h a(q, v)`, `q⁺ = q + h v⁺`), which
//! is the leapfrog (Störmer-Verlet) scheme with the velocity stored half a step behind the
//! position: after a step, MuJoCo's `qvel` is the velocity at `t − h/2`, not at `t`. Read as the
//! velocity at `t` it is wrong by `h a/2` (first order), and a plant started from it follows
//! another trajectory: over the cross-check's 1 s replay that alone drifts 1.005 mm from the rigid
//! plant. So with those integrators the plant reports (and its rate loop uses) `qvel + h qacc/2`,
//! the velocity at `t` to second order, and places a given state with `qvel = v − h a/2`. With
//! `RK4`, whose `qvel` is the velocity at `t`, the correction is zero.
//!
//! External forces under those integrators. A force `F_k` held over the step `[t_k, t_k + h)`
//! moves a body by `h² F_k/2m` in that step, but a staggered step applies all of `h F_k/m` to
//! the velocity that then moves the position a whole step: the body lands `h² F_k/2m` ahead, and
//! the displacement of a force that jumps (a strike) comes half a step early, a lasting offset of
//! `h Δv/2` (exp-strikes: 1.1 % off the rigid plant's mean error). Applied half in the step it
//! starts and half in the next, MuJoCo gets `(F_{k−1} + F_k)/2` in step `k`, the staggered form of
//! the held force (velocity Verlet's two half kicks), and positions follow the held force
//! exactly. The velocity read after a step in which the force jumped is then off by
//! `h (F_k − F_{k−1})/4m` for that step only.

use crate::frame::{flip, mj_quat_from_paper_rotation, paper_rotation_from_mj_quat};
use crate::mjcf::model_xml;
use crate::state::{ExternalForces, RigidPhysics, RigidState, StepReport};
use crate::vehicle::{FlightController, Integrator, RateLoopParams, VehicleParams};
use controller::Command;
use controller::state::{StateReader, StateWriter};
use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::MjtObjBase;
use nalgebra::{Vector3, Vector4};

/// The MuJoCo plant.
#[derive(Clone)]
pub struct MujocoPlant {
    data: MjData<Box<MjModel>>,
    pub params: VehicleParams,
    flight: FlightController,
    quad_qpos: usize,
    quad_qvel: usize,
    load_qpos: usize,
    load_qvel: usize,
    quad_body: usize,
    load_body: usize,
    tension_adr: usize,
    report: StepReport,
    /// `h/2` [s] for the leapfrog-staggered integrators (`Euler`, `implicitfast`), 0 for `RK4`.
    half_step: f64,
    /// `h/2 · qacc` of the last evaluation [MuJoCo units]: `qvel + lead` is the velocity at the
    /// state's time (module doc).
    lead: Vec<f64>,
    /// The external forces `[quadrotor, load]` held over the previous step (MuJoCo frame) [N],
    /// for the staggered integrators' half kicks (module doc).
    previous_forces: [Vector3<f64>; 2],
}

fn id(model: &MjModel, kind: MjtObjBase, name: &str) -> Result<usize, String> {
    model
        .name_to_id(kind, name)
        .ok_or_else(|| format!("generated model lacks '{name}'"))
}

impl MujocoPlant {
    /// Build the model from `params` with physics step `timestep` [s] and place it in
    /// `initial` (paper frame).
    pub fn new(
        params: VehicleParams,
        rate_loop: RateLoopParams,
        timestep: f64,
        initial: &RigidState,
    ) -> Result<Self, String> {
        params.validate()?;
        rate_loop.validate()?;
        VehicleParams::check_timestep(timestep)?;
        let model = MjModel::from_xml_string(&model_xml(&params, timestep))
            .map_err(|e| format!("MuJoCo rejected the generated model: {e}"))?;
        let quad_joint = id(&model, MjtObjBase::mjOBJ_JOINT, "quad_free")?;
        let load_joint = id(&model, MjtObjBase::mjOBJ_JOINT, "load_free")?;
        let sensor = id(&model, MjtObjBase::mjOBJ_SENSOR, "cable_tension")?;
        let half_step = match params.mujoco.integrator {
            Integrator::Rk4 => 0.0,
            Integrator::Euler | Integrator::Implicitfast => 0.5 * timestep,
        };
        let nv = model.nv() as usize;
        let mut plant = MujocoPlant {
            quad_qpos: model.jnt_qposadr()[quad_joint] as usize,
            quad_qvel: model.jnt_dofadr()[quad_joint] as usize,
            load_qpos: model.jnt_qposadr()[load_joint] as usize,
            load_qvel: model.jnt_dofadr()[load_joint] as usize,
            quad_body: id(&model, MjtObjBase::mjOBJ_BODY, "quad")?,
            load_body: id(&model, MjtObjBase::mjOBJ_BODY, "load")?,
            tension_adr: model.sensor_adr()[sensor] as usize,
            data: MjData::new(Box::new(model)),
            flight: FlightController::new(&params, &rate_loop),
            params,
            report: StepReport::default(),
            half_step,
            lead: vec![0.0; nv],
            previous_forces: [Vector3::zeros(); 2],
        };
        plant.set_state(initial);
        Ok(plant)
    }

    /// Put the system in `s` (paper frame), with no external force yet, and recompute derived
    /// quantities. With a staggered integrator the velocities stored are `v − h a/2`, `a` the
    /// acceleration in `s` (module doc).
    pub fn set_state(&mut self, s: &RigidState) {
        self.previous_forces = [Vector3::zeros(); 2];
        self.data.xfrc_applied_mut().fill([0.0; 6]);
        let (qq, ql) = (self.quad_qpos, self.load_qpos);
        let (vq, vl) = (self.quad_qvel, self.load_qvel);
        let qpos = self.data.qpos_mut();
        let p = flip(&s.p_q);
        qpos[qq..qq + 3].copy_from_slice(p.as_slice());
        qpos[qq + 3..qq + 7].copy_from_slice(&mj_quat_from_paper_rotation(&s.attitude));
        let p = flip(&s.p_l);
        qpos[ql..ql + 3].copy_from_slice(p.as_slice());
        qpos[ql + 3..ql + 7].copy_from_slice(&[1.0, 0.0, 0.0, 0.0]);
        let qvel = self.data.qvel_mut();
        // free joint: world-frame linear velocity, then body-frame angular velocity
        qvel[vq..vq + 3].copy_from_slice(flip(&s.v_q).as_slice());
        qvel[vq + 3..vq + 6].copy_from_slice(flip(&s.body_rates).as_slice());
        qvel[vl..vl + 3].copy_from_slice(flip(&s.v_l).as_slice());
        qvel[vl + 3..vl + 6].copy_from_slice(&[0.0; 3]);
        self.data
            .act_mut()
            .copy_from_slice(s.rotor_thrusts.as_slice());
        self.data.forward();
        if self.half_step > 0.0 {
            self.update_lead();
            for (v, l) in self.data.qvel_mut().iter_mut().zip(&self.lead) {
                *v -= l;
            }
            self.data.forward();
        }
        self.report = StepReport {
            tension: self.data.sensordata()[self.tension_adr],
            slack: self.is_slack(),
            saturated: false,
        };
    }

    /// `lead = h/2 · qacc`, from the evaluation MuJoCo just made.
    fn update_lead(&mut self) {
        let h2 = self.half_step;
        for (l, a) in self.lead.iter_mut().zip(self.data.qacc()) {
            *l = h2 * a;
        }
    }

    /// MuJoCo's velocity at the state's time: `qvel + lead` at `a..a+3` (module doc).
    fn velocity(&self, a: usize) -> Vector3<f64> {
        let (qvel, lead) = (self.data.qvel(), &self.lead);
        Vector3::new(
            qvel[a] + lead[a],
            qvel[a + 1] + lead[a + 1],
            qvel[a + 2] + lead[a + 2],
        )
    }

    /// The state in the paper's frame.
    pub fn state(&self) -> RigidState {
        let (qq, ql) = (self.quad_qpos, self.load_qpos);
        let (vq, vl) = (self.quad_qvel, self.load_qvel);
        let qpos = self.data.qpos();
        let v = |s: &[f64], a: usize| flip(&Vector3::new(s[a], s[a + 1], s[a + 2]));
        let act = self.data.act();
        RigidState {
            p_q: v(qpos, qq),
            v_q: flip(&self.velocity(vq)),
            attitude: paper_rotation_from_mj_quat(&qpos[qq + 3..qq + 7]),
            body_rates: flip(&self.velocity(vq + 3)),
            p_l: v(qpos, ql),
            v_l: flip(&self.velocity(vl)),
            rotor_thrusts: Vector4::new(act[0], act[1], act[2], act[3]),
        }
    }

    fn is_slack(&self) -> bool {
        let s = self.state();
        (s.tether(&Vector3::from(self.params.airframe.tether_offset)) - s.p_l).norm()
            < self.params.model.ell - 1e-6
    }

    /// One physics step: the flight controller turns `(T, ω_Q)` into rotor commands, the
    /// external forces (paper frame, at the centres of mass) go to `xfrc_applied` (with a
    /// staggered integrator, half this step's and half the previous one's: module doc),
    /// `mj_step`.
    pub fn step(&mut self, command: &Command, forces: &ExternalForces) -> StepReport {
        let rates = flip(&self.velocity(self.quad_qvel + 3));
        let rotors = self
            .flight
            .rotor_command(command.thrust, &command.body_rates, &rates);
        self.data
            .ctrl_mut()
            .copy_from_slice(rotors.thrusts.as_slice());
        let (mut fq, mut fl) = (flip(&forces.quad), flip(&forces.load));
        if self.half_step > 0.0 {
            let [pq, pl] = self.previous_forces;
            self.previous_forces = [fq, fl];
            fq = (fq + pq) * 0.5;
            fl = (fl + pl) * 0.5;
        }
        let (bq, bl) = (self.quad_body, self.load_body);
        let x = self.data.xfrc_applied_mut();
        x[bq] = [fq.x, fq.y, fq.z, 0.0, 0.0, 0.0];
        x[bl] = [fl.x, fl.y, fl.z, 0.0, 0.0, 0.0];
        self.data.step();
        if self.half_step > 0.0 {
            self.update_lead();
        }
        self.report = StepReport {
            tension: self.data.sensordata()[self.tension_adr],
            slack: self.is_slack(),
            saturated: rotors.saturated,
        };
        self.report
    }

    pub fn report(&self) -> StepReport {
        self.report
    }

    /// MuJoCo's data, for whatever this interface does not cover (and benchmarks).
    pub fn data_mut(&mut self) -> &mut MjData<Box<MjModel>> {
        &mut self.data
    }

    /// Physics step [s].
    pub fn timestep(&self) -> f64 {
        self.data.model_opt().timestep
    }

    /// Simulation time [s].
    pub fn time(&self) -> f64 {
        self.data.ffi().time
    }

    /// MuJoCo's whole integration state (`mjSTATE_INTEGRATION`: time, positions, velocities,
    /// actuator states, warm start, controls, applied forces), the velocity lead and the previous
    /// step's external forces (module doc), and the last step's report, for FMU state copies.
    pub fn save_state(&self, w: &mut StateWriter) {
        let state = self.data.state(MjtState::mjSTATE_INTEGRATION as u32);
        w.u32(state.len() as u32);
        for x in state.iter() {
            w.f64(*x);
        }
        for x in self
            .lead
            .iter()
            .chain(self.previous_forces.iter().flatten())
        {
            w.f64(*x);
        }
        w.f64(self.report.tension);
        w.u8(self.report.slack as u8);
        w.u8(self.report.saturated as u8);
    }

    /// Restore what [`MujocoPlant::save_state`] wrote, into a plant built from the same
    /// parameters.
    pub fn restore_state(&mut self, r: &mut StateReader) -> Result<(), String> {
        let n = r.u32()? as usize;
        let expected = self
            .data
            .model()
            .state_size(MjtState::mjSTATE_INTEGRATION as u32);
        if n != expected {
            return Err(format!(
                "MuJoCo state has {n} numbers, this model's {expected}"
            ));
        }
        let state = (0..n)
            .map(|_| r.f64())
            .collect::<Result<Vec<f64>, String>>()?;
        let lead = (0..self.lead.len())
            .map(|_| r.f64())
            .collect::<Result<Vec<f64>, String>>()?;
        let mut previous_forces = [Vector3::zeros(); 2];
        for x in previous_forces.iter_mut().flatten() {
            *x = r.f64()?;
        }
        let report = StepReport {
            tension: r.f64()?,
            slack: r.u8()? != 0,
            saturated: r.u8()? != 0,
        };
        self.data
            .set_state(&state, MjtState::mjSTATE_INTEGRATION as u32)
            .map_err(|e| format!("MuJoCo refused the state: {e}"))?;
        self.report = report;
        self.lead = lead;
        self.previous_forces = previous_forces;
        Ok(())
    }

    /// Total count of MuJoCo warnings raised so far.
    pub fn warnings(&self) -> i32 {
        self.data.ffi().warning.iter().map(|w| w.number).sum()
    }
}

impl RigidPhysics for MujocoPlant {
    fn physics_step(&mut self, command: &Command, forces: &ExternalForces) -> StepReport {
        self.step(command, forces)
    }
    fn rigid_state(&self) -> RigidState {
        self.state()
    }
}
