//! The plant FMU through its C ABI, loaded from a folder that holds only what the FMU's
//! `binaries/linux64/` holds (the library and `libmujoco.so.3.17.0`, found through `$ORIGIN`),
//! driven by the in-process controller: the same trajectory as `qsls run --plant <kind>`.

use controller::math::attitude_from_quaternion;
use controller::{Choice, Controller, Measurement};
use nalgebra::Vector3;
use qsls::scenario::{self, Overrides, PlantKind, Scenario};
use qsls_fmi::host::{FmiLibrary, HostInstance};
use qsls_fmi::model::FmuModel;
use qsls_plant_fmu::description::MUJOCO_LIBRARY;
use qsls_plant_fmu::model::PlantModel;
use qsls_plant_fmu::variables::{Index, variables};
use std::ffi::c_int;
use std::path::PathBuf;

const OK: c_int = 0;
const ERROR: c_int = 3;

/// A folder with the plant library and the MuJoCo library beside it, as in the FMU.
fn fmu_binaries() -> PathBuf {
    static BUILT: std::sync::OnceLock<Result<PathBuf, String>> = std::sync::OnceLock::new();
    BUILT
        .get_or_init(|| {
            // the library `make test` packed (QSLS_PLANT_FMU_LIBRARY), else this tree's, built
            let so = match std::env::var("QSLS_PLANT_FMU_LIBRARY") {
                Ok(path) => PathBuf::from(path),
                Err(_) => {
                    let exe = std::env::current_exe().unwrap();
                    let target = exe.parent().unwrap().parent().unwrap().to_path_buf();
                    let mut cmd = std::process::Command::new(env!("CARGO"));
                    cmd.args(["build", "--quiet", "-p", "qsls-plant-fmu", "--lib"]);
                    if target.ends_with("release") {
                        cmd.arg("--release");
                    }
                    let status = cmd.status().map_err(|e| format!("cannot run cargo: {e}"))?;
                    let so = target.join("libqsls_plant_fmu.so");
                    if !status.success() || !so.exists() {
                        return Err(format!("building {} failed", so.display()));
                    }
                    so
                }
            };
            eprintln!("testing the plant FMU library {}", so.display());
            let dir = std::env::temp_dir().join(format!("qsls-plant-fmu-{}", std::process::id()));
            std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
            let mujoco = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("../.mujoco/lib-installed-by-make-setup")
                .join(MUJOCO_LIBRARY);
            std::fs::copy(&so, dir.join("QslsPlant.so")).map_err(|e| e.to_string())?;
            std::fs::copy(&mujoco, dir.join(MUJOCO_LIBRARY))
                .map_err(|e| format!("{}: {e}", mujoco.display()))?;
            Ok(dir.join("QslsPlant.so"))
        })
        .clone()
        .unwrap()
}

fn lib() -> FmiLibrary {
    FmiLibrary::load(&fmu_binaries()).expect("the plant FMU library loads with all 34 functions")
}

fn ix() -> Index {
    variables().index
}

fn vr(name: &str) -> u32 {
    variables()
        .vr(name)
        .unwrap_or_else(|| panic!("no variable {name}")) as u32
}

fn u(v: &[usize]) -> Vec<u32> {
    v.iter().map(|&x| x as u32).collect()
}

/// The plant FMU's outputs as a measurement.
fn measurement(inst: &HostInstance) -> Measurement {
    let ix = ix();
    let mut out = [0.0; 16];
    let vrs: Vec<u32> = [
        &ix.load_position[..],
        &ix.load_velocity[..],
        &ix.quad_position[..],
        &ix.quad_velocity[..],
        &ix.attitude[..],
    ]
    .concat()
    .iter()
    .map(|&x| x as u32)
    .collect();
    assert_eq!(inst.get_real(&vrs, &mut out), OK, "{}", inst.log_text());
    let v = |k: usize| Vector3::new(out[k], out[k + 1], out[k + 2]);
    Measurement {
        load_position: v(0),
        load_velocity: v(3),
        quad_position: v(6),
        quad_velocity: v(9),
        attitude: attitude_from_quaternion([out[12], out[13], out[14], out[15]]).unwrap(),
    }
}

/// The plant FMU (kind `kind`, the scenario's seed) flown by the scenario's controller in
/// process over `seconds`: the load positions at each control step.
fn fly_fmu(s: &Scenario, kind: PlantKind, seconds: f64) -> Vec<Vector3<f64>> {
    let lib = lib();
    let inst = HostInstance::new(&lib, "plant", PlantModel::guid(), false).unwrap();
    let integers = [
        (vr("plant.kind"), kind.value() as i32),
        (vr("disturbance.seed"), s.disturbance.seed as i32),
        (vr("disturbance.brownian"), s.disturbance.brownian as i32),
        (
            vr("mujoco.integrator"),
            s.plant.mujoco.integrator.value() as i32,
        ),
    ];
    assert_eq!(
        inst.initialize(0.0, &[], &integers),
        OK,
        "{}",
        inst.log_text()
    );
    let mut ctl: Box<dyn Controller> = s.law_spec().build();
    let traj = s.trajectory.build();
    let h = s.control_period_s;
    let steps = (seconds / h).round() as usize;
    let mut path = Vec::with_capacity(steps);
    for i in 0..steps {
        let t = i as f64 * h;
        let m = measurement(&inst);
        path.push(m.load_position);
        let out = ctl.update(t, &m, &traj.sample(t)).unwrap();
        let c = out.command;
        let cmd_vrs = u(&[
            ix().thrust,
            ix().body_rates[0],
            ix().body_rates[1],
            ix().body_rates[2],
        ]);
        let cmd = [c.thrust, c.body_rates.x, c.body_rates.y, c.body_rates.z];
        assert_eq!(inst.set_real(&cmd_vrs, &cmd), OK);
        assert_eq!(inst.do_step(t, h), OK, "{}", inst.log_text());
    }
    path
}

/// The largest distance between the FMU's load path and `qsls run`'s, for `kind`.
fn compare(kind: PlantKind, seconds: f64) -> f64 {
    compare_with(kind, seconds, &[])
}

/// The same, with further `--set`s on the scenario.
fn compare_with(kind: PlantKind, seconds: f64, sets: &[&str]) -> f64 {
    let mut all = vec![
        format!("duration_s={seconds}"),
        format!("window_s=[0,{seconds}]"),
    ];
    all.extend(sets.iter().map(|s| s.to_string()));
    let s = scenario::load_with(
        "sim-lissajous",
        &all,
        &Overrides {
            plant: Some(kind),
            controller: None,
            ..Default::default()
        },
    )
    .unwrap();
    let run = s.run().unwrap();
    let fmu = fly_fmu(&s, kind, seconds);
    let worst = fmu
        .iter()
        .zip(&run.samples)
        .map(|(a, b)| (a - b.p_l).norm())
        .fold(0.0, f64::max);
    eprintln!(
        "plant FMU ({}) against qsls run --plant {}, sim-lissajous, {} steps: largest load-position difference {worst:.3e} m",
        kind.name(),
        kind.name(),
        fmu.len()
    );
    worst
}

#[test]
fn analytic_plant_fmu_flies_the_same_trajectory_as_qsls_run() {
    assert!(compare(PlantKind::Analytic, 60.0) < 1e-9);
}

#[test]
fn rigid_plant_fmu_flies_the_same_trajectory_as_qsls_run() {
    assert!(compare(PlantKind::Rigid, 60.0) < 1e-9);
}

#[test]
fn mujoco_plant_fmu_flies_the_same_trajectory_as_qsls_run() {
    assert!(compare(PlantKind::Mujoco, 20.0) < 1e-9);
}

#[test]
fn mujoco_plant_fmu_with_the_rk4_integrator_flies_the_same_trajectory_as_qsls_run() {
    assert!(
        compare_with(
            PlantKind::Mujoco,
            10.0,
            &["plant.mujoco.integrator=\"rk4\""]
        ) < 1e-9
    );
}

#[test]
fn bad_parameters_and_inputs_are_refused_with_a_log_line_and_the_host_lives() {
    let lib = lib();
    for (name, value, needle) in [
        (
            "model.m_l",
            0.0,
            "model.m_l = 0 is outside its admissible range (0, 1000] kg",
        ),
        (
            "model.m_q",
            -1.0,
            "model.m_q = -1 is outside its admissible range",
        ),
        (
            "model.ell",
            1e9,
            "model.ell = 1e9 is outside its admissible range (0, 100] m",
        ),
        (
            "plant.dt",
            0.0,
            "plant.dt = 0 is outside its admissible range",
        ),
    ] {
        let inst = HostInstance::new(&lib, "bad", PlantModel::guid(), false).unwrap();
        assert_eq!(inst.set_real(&[vr(name)], &[value]), ERROR);
        assert!(inst.log_text().contains(needle), "{}", inst.log_text());
    }
    let inst = HostInstance::new(&lib, "bad", PlantModel::guid(), false).unwrap();
    let s = unsafe { (lib.set_integer)(inst.c, &vr("plant.kind"), 1, &7) };
    assert_eq!(s, ERROR);
    assert!(
        inst.log_text()
            .contains("plant.kind = 7 is not a plant (0 analytic, 1 mujoco, 2 rigid)"),
        "{}",
        inst.log_text()
    );
    let inst = HostInstance::new(&lib, "nan", PlantModel::guid(), false).unwrap();
    assert_eq!(inst.initialize(0.0, &[], &[]), OK);
    assert_eq!(inst.set_real(&[ix().thrust as u32], &[f64::NAN]), ERROR);
    assert!(
        inst.log_text()
            .contains("command.thrust = NaN is not finite")
    );
    let inst = HostInstance::new(&lib, "step", PlantModel::guid(), false).unwrap();
    assert_eq!(inst.initialize(0.0, &[], &[]), OK);
    assert_eq!(inst.do_step(0.0, 0.0), ERROR);
    assert!(
        inst.log_text()
            .contains("communicationStepSize must be positive")
    );
}

#[test]
fn a_quadrotor_pushed_onto_the_load_slackens_the_cable_and_it_is_reported_not_an_error() {
    let lib = lib();
    let inst = HostInstance::new(&lib, "slack", PlantModel::guid(), false).unwrap();
    // the rigid plant at hover thrust, no disturbance, the quadrotor pushed down by 5 N (an
    // external force input) so that it falls onto the load
    let integers = [
        (vr("plant.kind"), PlantKind::Rigid.value() as i32),
        (vr("disturbance.brownian"), 0),
    ];
    assert_eq!(
        inst.initialize(0.0, &[], &integers),
        OK,
        "{}",
        inst.log_text()
    );
    let hover = (0.21 + 0.05) * 9.81;
    assert_eq!(inst.set_real(&[ix().thrust as u32], &[hover]), OK);
    assert_eq!(inst.set_real(&[ix().quad_force[2] as u32], &[5.0]), OK);
    let mut slack_seen = false;
    for i in 0..200 {
        assert_eq!(
            inst.do_step(i as f64 * 1e-3, 1e-3),
            OK,
            "{}",
            inst.log_text()
        );
        let mut s = [0];
        unsafe { (lib.get_integer)(inst.c, &(ix().slack as u32), 1, s.as_mut_ptr()) };
        slack_seen |= s[0] == 1;
    }
    assert!(slack_seen, "the cable never went slack");
    let mut tension = [f64::NAN];
    assert_eq!(inst.get_real(&[ix().tension as u32], &mut tension), OK);
    assert_eq!(tension[0], 0.0, "a slack cable carries no tension");
}

#[test]
fn state_saved_mid_flight_and_restored_continues_bit_identically() {
    for kind in [PlantKind::Analytic, PlantKind::Rigid, PlantKind::Mujoco] {
        let lib = lib();
        let inst = HostInstance::new(&lib, "s", PlantModel::guid(), false).unwrap();
        assert_eq!(
            inst.initialize(0.0, &[], &[(vr("plant.kind"), kind.value() as i32)]),
            OK
        );
        let hover = (0.21 + 0.05) * 9.81;
        assert_eq!(inst.set_real(&[ix().thrust as u32], &[hover]), OK);
        for i in 0..100 {
            assert_eq!(inst.do_step(i as f64 * 1e-3, 1e-3), OK);
        }
        let bytes = inst.serialize_state().unwrap();
        let run = |from: usize| -> Vec<u64> {
            (from..from + 100)
                .flat_map(|i| {
                    assert_eq!(inst.do_step(i as f64 * 1e-3, 1e-3), OK);
                    let m = measurement(&inst);
                    [m.load_position.x, m.quad_velocity.z]
                })
                .map(f64::to_bits)
                .collect()
        };
        let first = run(100);
        assert_eq!(inst.deserialize_state(&bytes), OK, "{}", inst.log_text());
        assert!(
            run(100) == first,
            "{}: the restored state did not continue identically",
            kind.name()
        );
    }
}
