//! The built FMU library through its C ABI (loaded with libloading, as an importer does).
//! `make test` builds it first; so does `cargo build --release -p qsls-fmu`.

use controller::{
    Choice, Controller, DerivativeModel, GeometricController, GeometricParams, LawKind, LawSpec,
    ModelParams, UdeController, UdeParams,
};
use qsls::disturbance::{DisturbanceConfig, Disturbances};
use qsls::plant::Plant;
use qsls::plant::analytic::{InitialState, PaperPlant};
use qsls_fmi::host::{FmiLibrary, HostInstance};
use qsls_fmi::model::FmuModel;
use qsls_fmu::model::Model;
use qsls_fmu::model::{attitude_from_quaternion, quaternion_from_attitude};
use qsls_fmu::variables::{Index, variables};
use std::ffi::c_int;
use std::path::PathBuf;

const OK: c_int = 0;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;
const H: f64 = 1e-3;

/// The cdylib of this very source tree: the one `QSLS_FMU_LIBRARY` names (`make test` passes
/// the library it packed into the FMU, linked against glibc 2.17), else the test builds it (a
/// no-op when it is up to date) with its own cargo and profile.
fn library_path() -> PathBuf {
    static BUILT: std::sync::OnceLock<Result<PathBuf, String>> = std::sync::OnceLock::new();
    BUILT
        .get_or_init(|| {
            if let Ok(path) = std::env::var("QSLS_FMU_LIBRARY") {
                eprintln!("testing the FMU library {path}");
                return Ok(PathBuf::from(path));
            }
            // tests run from target/<profile>/deps/
            let exe = std::env::current_exe().unwrap();
            let dir = exe.parent().unwrap().parent().unwrap().to_path_buf();
            let mut cmd = std::process::Command::new(env!("CARGO"));
            cmd.args(["build", "--quiet", "-p", "qsls-fmu", "--lib"]);
            if dir.ends_with("release") {
                cmd.arg("--release");
            }
            let status = cmd.status().map_err(|e| format!("cannot run cargo: {e}"))?;
            let so = dir.join("libqsls_fmu.so");
            if !status.success() || !so.exists() {
                return Err(format!("building {} failed", so.display()));
            }
            Ok(so)
        })
        .clone()
        .unwrap()
}

fn lib() -> FmiLibrary {
    FmiLibrary::load(&library_path()).expect("FMU library loads with all 34 functions")
}

fn ix() -> Index {
    variables().index
}

/// The value reference of the variable `name`.
fn vr(name: &str) -> usize {
    variables()
        .vr(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
}

/// The enumeration value of a choice, as the FMU's Integer.
fn item<T: Choice>(c: T) -> i32 {
    c.value() as i32
}

fn u(v: &[usize]) -> Vec<u32> {
    v.iter().map(|&x| x as u32).collect()
}

/// Inputs (positions, velocities, quaternion) from a measurement.
fn set_inputs(inst: &HostInstance, m: &controller::Measurement) -> c_int {
    let ix = ix();
    let q = quaternion_from_attitude(&m.attitude);
    let mut vrs = Vec::new();
    let mut vals = Vec::new();
    for (vr, v) in [
        (ix.load_position, m.load_position),
        (ix.load_velocity, m.load_velocity),
        (ix.quad_position, m.quad_position),
        (ix.quad_velocity, m.quad_velocity),
    ] {
        vrs.extend(u(&vr));
        vals.extend(v.iter());
    }
    vrs.extend(u(&ix.attitude));
    vals.extend(q);
    inst.set_real(&vrs, &vals)
}

/// The command outputs `[T, ω_Q]`.
fn command(inst: &HostInstance) -> [f64; 4] {
    let ix = ix();
    let mut out = [0.0; 4];
    let vrs = u(&[
        ix.thrust,
        ix.body_rates[0],
        ix.body_rates[1],
        ix.body_rates[2],
    ]);
    assert_eq!(inst.get_real(&vrs, &mut out), OK);
    out
}

/// A closed loop: the FMU flies the analytic plant for `steps` control steps from `t0`.
struct Rig {
    plant: PaperPlant,
    dist: Disturbances,
    t: f64,
    steps: u64,
}

impl Rig {
    fn new(seed: u64) -> Self {
        Rig {
            plant: PaperPlant::new(ModelParams::default(), &InitialState::default(), H),
            dist: Disturbances::new(&DisturbanceConfig {
                seed,
                ..Default::default()
            }),
            t: 0.0,
            steps: 0,
        }
    }
    fn start(&self, inst: &HostInstance) {
        self.start_with(inst, &[]);
    }
    /// Start with Integer parameters `(vr, value)` set first (e.g. `controller.law`).
    fn start_with(&self, inst: &HostInstance, integers: &[(usize, i32)]) {
        let s = unsafe {
            let mut s = (inst.lib.setup_experiment)(inst.c, 0, 0.0, 0.0, 0, 0.0);
            s = s.max((inst.lib.enter_initialization_mode)(inst.c));
            for &(vr, v) in integers {
                s = s.max((inst.lib.set_integer)(inst.c, &(vr as u32), 1, &v));
            }
            s = s.max(set_inputs(inst, &self.plant.measurement()));
            s.max((inst.lib.exit_initialization_mode)(inst.c))
        };
        assert_eq!(s, OK, "{}", inst.log_text());
    }
    fn step(&mut self, inst: &HostInstance) -> [f64; 4] {
        assert_eq!(set_inputs(inst, &self.plant.measurement()), OK);
        assert_eq!(inst.do_step(self.t, H), OK, "{}", inst.log_text());
        let c = command(inst);
        let cmd = controller::Command {
            thrust: c[0],
            body_rates: nalgebra::Vector3::new(c[1], c[2], c[3]),
        };
        let f = self.dist.forces(self.t, H);
        self.plant.advance(&cmd, &f, H);
        self.steps += 1;
        self.t = self.steps as f64 * H;
        c
    }
}

#[test]
fn closed_loop_through_the_c_abi_is_bit_identical_to_the_in_process_controller() {
    closed_loop_matches_in_process(&[], &mut UdeController::new(UdeParams::default()), 0.05);
}

#[test]
fn geometric_law_through_the_c_abi_is_bit_identical_to_the_in_process_controller() {
    closed_loop_matches_in_process(
        &[(vr("controller.law"), item(LawKind::Geometric))],
        &mut GeometricController::new(GeometricParams::default()),
        0.05,
    );
}

/// Every law, chosen through the FMU by its `controller.law` enumeration value, flies the
/// `sim-lissajous-nodist` closed loop (Lissajous at 0.5 m/s, the paper's initial state, no
/// Brownian forces) bit-identically to [`LawSpec::build`] in process: a new law cannot be
/// half-added to the FMU. (2 s: `ude-paper` diverges after about 3 s.)
#[test]
fn every_law_by_its_enumeration_value_is_bit_identical_to_its_law_spec_in_process() {
    for &kind in LawKind::ALL {
        let mut ctl = LawSpec::of(kind).build();
        closed_loop_matches_in_process_with(
            &[(vr("controller.law"), item(kind))],
            ctl.as_mut(),
            false,
            None,
            2000,
        );
    }
}

/// The UDE law with the derivative model `options.derivatives = value`, in process.
fn ude_with(derivatives: controller::DerivativeModel) -> UdeController {
    let mut p = UdeParams::default();
    p.options.derivatives = derivatives;
    UdeController::new(p)
}

#[test]
fn numerical_derivatives_through_the_c_abi_are_bit_identical_to_the_in_process_controller() {
    let mut ctl = ude_with(controller::DerivativeModel::Numerical);
    closed_loop_matches_in_process(
        &[(vr("options.derivatives"), item(DerivativeModel::Numerical))],
        &mut ctl,
        0.05,
    );
}

#[test]
fn disturbance_free_derivatives_through_the_c_abi_are_bit_identical_to_the_in_process_controller() {
    let mut ctl = ude_with(controller::DerivativeModel::DisturbanceFree);
    closed_loop_matches_in_process(
        &[(
            vr("options.derivatives"),
            item(DerivativeModel::DisturbanceFree),
        )],
        &mut ctl,
        0.05,
    );
}

#[test]
fn paper_derivatives_through_the_c_abi_are_bit_identical_to_the_in_process_controller() {
    // the paper's printed definition diverges (after about 3 s): compare the first 2 s
    let mut ctl = ude_with(controller::DerivativeModel::PaperNominal);
    closed_loop_matches_in_process_with(
        &[(
            vr("options.derivatives"),
            item(DerivativeModel::PaperNominal),
        )],
        &mut ctl,
        true,
        None,
        2000,
    );
}

/// 20 s of the FMU (with the Integer parameters `integers` set) flying the analytic plant with
/// disturbances, against `ctl` in process on a second copy of the same plant; the FMU's load
/// error at the end must be under `bound` [m].
fn closed_loop_matches_in_process(integers: &[(usize, i32)], ctl: &mut dyn Controller, bound: f64) {
    closed_loop_matches_in_process_with(integers, ctl, true, Some(bound), 20_000)
}

/// As [`closed_loop_matches_in_process`], with the Brownian forces on or off, for `steps` steps,
/// and the final error checked against `bound` where one is given.
fn closed_loop_matches_in_process_with(
    integers: &[(usize, i32)],
    ctl: &mut dyn Controller,
    brownian: bool,
    bound: Option<f64>,
    steps: usize,
) {
    let lib = lib();
    let inst = HostInstance::new(&lib, "a", Model::guid(), false).unwrap();
    let config = DisturbanceConfig {
        seed: 1,
        brownian,
        ..Default::default()
    };
    let mut rig = Rig::new(1);
    rig.dist = Disturbances::new(&config);
    rig.start_with(&inst, integers);
    // In process: the same controller type, the same plant and disturbances.
    let traj = controller::TrajectorySpec::Lissajous {
        v_d: 0.5,
        offset: [0.0; 3],
    }
    .build();
    let mut plant = PaperPlant::new(ModelParams::default(), &InitialState::default(), H);
    let mut dist = Disturbances::new(&config);
    for i in 0..steps {
        let t = i as f64 * H;
        let mut m = plant.measurement();
        m.attitude = attitude_from_quaternion(quaternion_from_attitude(&m.attitude)).unwrap();
        let out = ctl.update(t, &m, &traj.sample(t)).unwrap();
        let via_fmu = rig.step(&inst);
        let direct = [
            out.command.thrust,
            out.command.body_rates.x,
            out.command.body_rates.y,
            out.command.body_rates.z,
        ];
        assert_eq!(
            via_fmu.map(f64::to_bits),
            direct.map(f64::to_bits),
            "differ at t = {t}"
        );
        plant.advance(&out.command, &dist.forces(t, H), H);
    }
    assert_eq!(
        rig.plant.state, plant.state,
        "the two plants ended in different states"
    );
    // and it tracked: the error is small at the end
    if let Some(bound) = bound {
        let mut e = [0.0];
        inst.get_real(&[ix().e_p_norm as u32], &mut e);
        assert!(e[0] < bound, "load error {} m after {steps} steps", e[0]);
    }
}

fn expect_error(inst: &HostInstance, status: c_int, want: c_int, needle: &str) {
    assert_eq!(
        status,
        want,
        "status for '{needle}'; log:\n{}",
        inst.log_text()
    );
    let log = inst.log_text();
    assert!(
        log.contains(needle),
        "log should mention '{needle}':\n{log}"
    );
}

fn running(lib: &FmiLibrary) -> (HostInstance<'_>, Rig) {
    let inst = HostInstance::new(lib, "bad", Model::guid(), false).unwrap();
    let rig = Rig::new(3);
    rig.start(&inst);
    (inst, rig)
}

#[test]
fn non_finite_input_is_refused_with_error_and_reset_recovers() {
    let lib = lib();
    let (inst, mut rig) = running(&lib);
    rig.step(&inst);
    let s = inst.set_real(&[ix().load_position[0] as u32], &[f64::NAN]);
    expect_error(&inst, s, ERROR, "load.position[1] = NaN is not finite");
    // the instance is now in the Error state: stepping is refused, reset recovers
    assert_eq!(inst.do_step(rig.t, H), ERROR);
    assert_eq!(unsafe { (lib.reset)(inst.c) }, OK);
    let mut fresh = Rig::new(3);
    fresh.start(&inst);
    fresh.step(&inst);
}

#[test]
fn non_positive_and_absurd_masses_and_cable_lengths_are_refused_with_their_range() {
    let lib = lib();
    for (vr, name) in [
        (vr("model.m_l"), "model.m_l"),
        (vr("model.m_q"), "model.m_q"),
        (vr("model.ell"), "model.ell"),
    ] {
        let inst = HostInstance::new(&lib, "m", Model::guid(), false).unwrap();
        unsafe { (lib.enter_initialization_mode)(inst.c) };
        expect_error(
            &inst,
            inst.set_real(&[vr as u32], &[0.0]),
            ERROR,
            &format!("{name} = 0 is outside its admissible range (0, "),
        );
        let inst = HostInstance::new(&lib, "m", Model::guid(), false).unwrap();
        expect_error(&inst, inst.set_real(&[vr as u32], &[-1.0]), ERROR, name);
        let inst = HostInstance::new(&lib, "m", Model::guid(), false).unwrap();
        expect_error(
            &inst,
            inst.set_real(&[vr as u32], &[1e9]),
            ERROR,
            &format!("{name} = 1e9 is outside its admissible range"),
        );
    }
}

#[test]
fn bad_step_sizes_and_mismatched_communication_points_are_refused() {
    let lib = lib();
    for (t, h, needle) in [
        (0.0, 0.0, "must be positive"),
        (0.0, -1e-3, "must be positive"),
        (0.0, f64::NAN, "must be positive"),
        (0.5, H, "does not match"),
    ] {
        let (inst, _rig) = running(&lib);
        expect_error(&inst, inst.do_step(t, h), ERROR, needle);
    }
}

#[test]
fn wrong_guid_and_null_callbacks_give_no_instance() {
    let lib = lib();
    let err = HostInstance::new(&lib, "g", "{00000000-0000-0000-0000-000000000000}", false)
        .err()
        .unwrap();
    assert!(err.contains("does not match"), "{err}");
    let name = c"n";
    let g = std::ffi::CString::new(Model::guid()).unwrap();
    let c = unsafe {
        (lib.instantiate)(
            name.as_ptr(),
            1,
            g.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        )
    };
    assert!(c.is_null());
    // Model Exchange is refused too
    let inst = HostInstance::new(&lib, "x", Model::guid(), false).unwrap();
    let cb = inst._callbacks_ptr();
    let c = unsafe { (lib.instantiate)(name.as_ptr(), 0, g.as_ptr(), std::ptr::null(), cb, 0, 0) };
    assert!(c.is_null());
    assert!(
        inst.log_text().contains("Co-Simulation (1) only"),
        "{}",
        inst.log_text()
    );
}

#[test]
fn unknown_value_references_null_arrays_and_outputs_are_refused() {
    let lib = lib();
    let (inst, _) = running(&lib);
    let mut out = [0.0];
    expect_error(
        &inst,
        inst.get_real(&[9999], &mut out),
        ERROR,
        "unknown value reference 9999",
    );
    let (inst, _) = running(&lib);
    let s = unsafe { (lib.get_real)(inst.c, std::ptr::null(), 2, out.as_mut_ptr()) };
    expect_error(&inst, s, ERROR, "NULL with nvr = 2");
    let (inst, _) = running(&lib);
    expect_error(
        &inst,
        inst.set_real(&[ix().thrust as u32], &[1.0]),
        ERROR,
        "is an output",
    );
    let inst = HostInstance::new(&lib, "k", Model::guid(), false).unwrap();
    let v: c_int = 7;
    let s = unsafe { (lib.set_integer)(inst.c, &(ix().trajectory_kind as u32), 1, &v) };
    expect_error(
        &inst,
        s,
        ERROR,
        "trajectory.kind = 7 is not a trajectory kind (0 hover, 1 line, 2 lissajous, 3 figure-eight)",
    );
    let s = unsafe { (lib.get_real)(std::ptr::null_mut(), [0u32].as_ptr(), 1, out.as_mut_ptr()) };
    assert_eq!(s, ERROR, "a NULL instance is refused");
}

#[test]
fn fixed_parameters_cannot_change_after_initialisation_but_tunable_gains_can() {
    let lib = lib();
    let (inst, mut rig) = running(&lib);
    rig.step(&inst);
    assert_eq!(
        inst.set_real(&[vr("gains.k_l") as u32], &[5.0]),
        OK,
        "k_l is tunable"
    );
    rig.step(&inst);
    expect_error(
        &inst,
        inst.set_real(&[vr("model.m_l") as u32], &[0.03]),
        ERROR,
        "fixed parameter",
    );
}

#[test]
fn calls_out_of_order_are_refused_and_leave_the_instance_usable() {
    let lib = lib();
    let inst = HostInstance::new(&lib, "o", Model::guid(), false).unwrap();
    expect_error(&inst, inst.do_step(0.0, H), ERROR, "illegal call sequence");
    let s = unsafe { (lib.exit_initialization_mode)(inst.c) };
    expect_error(
        &inst,
        s,
        ERROR,
        "fmi2ExitInitializationMode: not allowed in state Instantiated",
    );
    let mut rig = Rig::new(1);
    rig.start(&inst); // still works
    rig.step(&inst);
    let s = unsafe { (lib.enter_initialization_mode)(inst.c) };
    expect_error(
        &inst,
        s,
        ERROR,
        "fmi2EnterInitializationMode: not allowed in state StepComplete",
    );
    rig.step(&inst);
}

#[test]
fn a_law_that_cannot_be_evaluated_discards_the_step_and_reports_how_far_it_got() {
    let lib = lib();
    let (inst, mut rig) = running(&lib);
    rig.step(&inst);
    rig.step(&inst);
    // a zero quaternion is not an attitude
    assert_eq!(inst.set_real(&u(&ix().attitude), &[0.0; 4]), OK);
    expect_error(
        &inst,
        inst.do_step(rig.t, 5.0 * H),
        DISCARD,
        "quad.attitude",
    );
    let (mut last, mut terminated) = (f64::NAN, -1);
    unsafe {
        assert_eq!((lib.get_real_status)(inst.c, 2, &mut last), OK);
        assert_eq!((lib.get_boolean_status)(inst.c, 3, &mut terminated), OK);
    }
    assert!(
        (last - rig.t).abs() < 1e-12,
        "last successful time {last}, expected {}",
        rig.t
    );
    assert_eq!(terminated, 0);
    assert_eq!(
        inst.do_step(rig.t, H),
        ERROR,
        "after a discard the step may not be retried without restoring state"
    );
}

#[test]
fn garbage_fmu_state_is_refused() {
    let lib = lib();
    let (inst, _) = running(&lib);
    let bytes = b"definitely not a state".map(|b| b as std::ffi::c_char);
    let mut st: *mut std::ffi::c_void = std::ptr::null_mut();
    let s = unsafe { (lib.deserialize)(inst.c, bytes.as_ptr(), bytes.len(), &mut st) };
    expect_error(&inst, s, ERROR, "bad magic");
    assert!(st.is_null());
}

#[test]
fn a_state_of_an_older_format_version_is_refused_with_its_version() {
    let lib = lib();
    let (inst, mut rig) = running(&lib);
    rig.step(&inst);
    let mut st: *mut std::ffi::c_void = std::ptr::null_mut();
    let mut size = 0;
    let mut bytes = unsafe {
        assert_eq!((lib.get_fmu_state)(inst.c, &mut st), OK);
        assert_eq!((lib.serialized_size)(inst.c, st, &mut size), OK);
        let mut bytes = vec![0 as std::ffi::c_char; size];
        assert_eq!((lib.serialize)(inst.c, st, bytes.as_mut_ptr(), size), OK);
        assert_eq!((lib.free_fmu_state)(inst.c, &mut st), OK);
        bytes
    };
    // the format version follows the 8-byte magic: make it the previous one
    for (b, v) in bytes[8..12].iter_mut().zip(6u32.to_le_bytes()) {
        *b = v as std::ffi::c_char;
    }
    let mut restored: *mut std::ffi::c_void = std::ptr::null_mut();
    let s = unsafe { (lib.deserialize)(inst.c, bytes.as_ptr(), size, &mut restored) };
    expect_error(
        &inst,
        s,
        ERROR,
        "state format version 6 was written by another release of this FMU; this one reads only version 7",
    );
    assert!(restored.is_null());
}

fn run_alone(lib: &FmiLibrary, seed: u64, steps: usize) -> Vec<[f64; 4]> {
    let inst = HostInstance::new(lib, "alone", Model::guid(), false).unwrap();
    let mut rig = Rig::new(seed);
    rig.start(&inst);
    (0..steps).map(|_| rig.step(&inst)).collect()
}

#[test]
fn interleaved_and_threaded_instances_are_independent() {
    let lib = lib();
    let steps = 3000;
    let (ref_a, ref_b) = (run_alone(&lib, 11, steps), run_alone(&lib, 12, steps));
    // interleaved in one thread
    let (ia, ib) = (
        HostInstance::new(&lib, "a", Model::guid(), false).unwrap(),
        HostInstance::new(&lib, "b", Model::guid(), false).unwrap(),
    );
    let (mut ra, mut rb) = (Rig::new(11), Rig::new(12));
    ra.start(&ia);
    rb.start(&ib);
    for k in 0..steps {
        assert_eq!(ra.step(&ia), ref_a[k]);
        assert_eq!(rb.step(&ib), ref_b[k]);
    }
    // four instances on two threads at once
    let results: Vec<Vec<[f64; 4]>> = std::thread::scope(|s| {
        let handles: Vec<_> = [11u64, 12, 11, 12]
            .into_iter()
            .map(|seed| {
                let lib = &lib;
                s.spawn(move || run_alone(lib, seed, steps))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(results[0], ref_a);
    assert_eq!(results[1], ref_b);
    assert_eq!(results[2], ref_a);
    assert_eq!(results[3], ref_b);
}

#[test]
fn state_get_set_and_serialize_round_trips_continue_bit_identically() {
    state_round_trips(&[]);
}

#[test]
fn state_round_trips_carry_the_numerical_differentiator_and_the_geometric_law() {
    state_round_trips(&[(vr("options.derivatives"), item(DerivativeModel::Numerical))]);
    state_round_trips(&[(
        vr("options.derivatives"),
        item(DerivativeModel::DisturbanceFree),
    )]);
    state_round_trips(&[(vr("controller.law"), item(LawKind::Geometric))]);
}

fn state_round_trips(integers: &[(usize, i32)]) {
    let lib = lib();
    let inst = HostInstance::new(&lib, "s", Model::guid(), false).unwrap();
    let mut rig = Rig::new(5);
    rig.start_with(&inst, integers);
    for _ in 0..1500 {
        rig.step(&inst);
    }
    let mut st: *mut std::ffi::c_void = std::ptr::null_mut();
    let (mut size, mut restored): (usize, *mut std::ffi::c_void) = (0, std::ptr::null_mut());
    let bytes = unsafe {
        assert_eq!((lib.get_fmu_state)(inst.c, &mut st), OK);
        assert_eq!((lib.serialized_size)(inst.c, st, &mut size), OK);
        let mut bytes = vec![0 as std::ffi::c_char; size];
        assert_eq!((lib.serialize)(inst.c, st, bytes.as_mut_ptr(), size), OK);
        bytes
    };
    let saved_rig = Rig {
        plant: rig.plant.clone(),
        dist: rig.dist.clone(),
        t: rig.t,
        steps: rig.steps,
    };
    let first: Vec<_> = (0..1000).map(|_| rig.step(&inst)).collect();
    // restore in memory
    unsafe { assert_eq!((lib.set_fmu_state)(inst.c, st), OK) };
    let mut r2 = Rig {
        plant: saved_rig.plant.clone(),
        dist: saved_rig.dist.clone(),
        t: saved_rig.t,
        steps: saved_rig.steps,
    };
    let second: Vec<_> = (0..1000).map(|_| r2.step(&inst)).collect();
    assert_eq!(first, second, "set FMU state");
    // restore from bytes into another instance
    let other = HostInstance::new(&lib, "t", Model::guid(), false).unwrap();
    unsafe {
        assert_eq!(
            (lib.deserialize)(other.c, bytes.as_ptr(), size, &mut restored),
            OK
        );
        assert_eq!((lib.set_fmu_state)(other.c, restored), OK);
        assert_eq!((lib.free_fmu_state)(other.c, &mut restored), OK);
        assert_eq!((lib.free_fmu_state)(inst.c, &mut st), OK);
    }
    assert!(st.is_null() && restored.is_null());
    let mut r3 = saved_rig;
    let third: Vec<_> = (0..1000).map(|_| r3.step(&other)).collect();
    assert_eq!(first, third, "deserialised FMU state");
}

#[test]
fn reset_and_rerun_equals_a_fresh_instance() {
    let lib = lib();
    let fresh = run_alone(&lib, 9, 1500);
    let inst = HostInstance::new(&lib, "r", Model::guid(), false).unwrap();
    let mut rig = Rig::new(4);
    rig.start(&inst);
    // change a tunable, run a while, then reset
    assert_eq!(inst.set_real(&[vr("gains.k_p") as u32], &[3.0]), OK);
    for _ in 0..700 {
        rig.step(&inst);
    }
    assert_eq!(unsafe { (lib.reset)(inst.c) }, OK);
    let mut rig = Rig::new(9);
    rig.start(&inst);
    let again: Vec<_> = (0..1500).map(|_| rig.step(&inst)).collect();
    assert_eq!(again, fresh);
}

#[test]
fn variable_communication_steps_sample_the_law_on_its_own_grid() {
    // h = 5 control periods with held inputs equals five 1-period steps with the same inputs.
    let lib = lib();
    let (a, _) = running(&lib);
    let (b, _) = running(&lib);
    assert_eq!(a.do_step(0.0, 5.0 * H), OK);
    for k in 0..5 {
        assert_eq!(b.do_step(k as f64 * H, H), OK, "{}", b.log_text());
    }
    assert_eq!(command(&a), command(&b));
    let mut n = [0 as c_int];
    unsafe { (lib.get_integer)(a.c, &(ix().samples as u32), 1, n.as_mut_ptr()) };
    assert_eq!(n[0], 5);
    // half periods: a sample only every second step
    let (c, _) = running(&lib);
    for k in 0..10 {
        assert_eq!(c.do_step(k as f64 * 0.5 * H, 0.5 * H), OK);
    }
    unsafe { (lib.get_integer)(c.c, &(ix().samples as u32), 1, n.as_mut_ptr()) };
    assert_eq!(n[0], 5);
    assert_eq!(command(&c), command(&b));
}
