//! The lab's imperfections (docs/realism.md) in the closed loop: each does what it says and
//! nothing else, the ideal profile changes nothing, MuJoCo and the rigid plant still agree with
//! the whole profile on, and the Monte-Carlo is reproducible from its seed.

use qsls::realism::Realism;
use qsls::scenario::{self, Overrides, PlantKind};

fn load(name: &str, sets: &[&str], plant: PlantKind) -> scenario::Scenario {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    scenario::load_with(
        name,
        &sets,
        &Overrides {
            plant: Some(plant),
            ..Default::default()
        },
    )
    .unwrap()
}

#[test]
fn the_ideal_profile_changes_nothing() {
    let plain = load(
        "sim-lissajous",
        &["duration_s=5", "window_s=[0,5]"],
        PlantKind::Rigid,
    );
    let ideal = load(
        "sim-lissajous",
        &["duration_s=5", "window_s=[0,5]", "realism=\"ideal\""],
        PlantKind::Rigid,
    );
    assert!(ideal.realism.is_ideal());
    let (a, b) = (plain.run().unwrap(), ideal.run().unwrap());
    assert_eq!(a.samples.len(), b.samples.len());
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert_eq!(x.p_l, y.p_l);
        assert_eq!(x.command, y.command);
    }
}

#[test]
fn a_gyro_bias_shows_in_the_rate_loop_as_a_commanded_offset() {
    // hovering on true states, the law ends up commanding the bias, so that the rate loop's
    // measured rate error is zero with the vehicle at rest
    let bias = [0.01, -0.02, 0.015];
    let s = load(
        "hover",
        &[
            "disturbance.brownian=false",
            "sensing.motion_capture=false",
            &format!(
                "realism.gyro_bias_rad_s=[{},{},{}]",
                bias[0], bias[1], bias[2]
            ),
        ],
        PlantKind::Rigid,
    );
    let out = s.run().unwrap();
    assert!(!out.summary.diverged);
    let last = out.samples.last().unwrap();
    for i in 0..3 {
        let c = last.command.body_rates[i];
        assert!(
            (c - bias[i]).abs() < 0.05 * bias[i].abs(),
            "axis {i}: {c} vs {}",
            bias[i]
        );
    }
    // without the bias it commands nothing of the sort
    let ideal = load(
        "hover",
        &["disturbance.brownian=false", "sensing.motion_capture=false"],
        PlantKind::Rigid,
    );
    let last = *ideal.run().unwrap().samples.last().unwrap();
    assert!(
        last.command.body_rates.norm() < 1e-6,
        "{}",
        last.command.body_rates
    );
}

#[test]
fn still_air_drag_opposes_the_motion() {
    // (that a still vehicle in still air feels none is the unit test in src/realism.rs)
    // flying the line
    let mut line = vec!["disturbance.brownian=false", "sensing.motion_capture=false"];
    line.extend(["realism.drag=true", "realism.rotor_drag_n_s_m=0.07"]);
    let out = load("sim-line", &line, PlantKind::Rigid).run().unwrap();
    // (on the load, whose velocity the log has, and where nothing else pushes without the
    // Brownian disturbance: its quadratic drag against the still air)
    // (the last sample holds no step, so no forces)
    let flown = &out.samples[..out.samples.len() - 1];
    let moving: Vec<_> = flown.iter().filter(|s| s.v_l.norm() > 0.3).collect();
    assert!(moving.len() > 100);
    for s in moving {
        let expect = -s.v_l * (3.8e-4 * s.v_l.norm());
        assert!(
            (s.forces.load - expect).norm() < 0.05 * expect.norm(),
            "at {}: {} vs {}",
            s.t,
            s.forces.load,
            expect
        );
    }
}

#[test]
fn mujoco_and_the_rigid_plant_agree_with_the_lab_profile_on() {
    let sets = ["realism=\"lab\""];
    let m = load("exp-lissajous-0.5", &sets, PlantKind::Mujoco)
        .run()
        .unwrap()
        .summary;
    let r = load("exp-lissajous-0.5", &sets, PlantKind::Rigid)
        .run()
        .unwrap()
        .summary;
    assert!(!m.diverged && !r.diverged);
    let (a, b) = (m.mean_load_error_m, r.mean_load_error_m);
    assert!((a - b).abs() <= 0.1 * b, "MuJoCo {a} vs rigid {b}");
    // and the profile did something: the ideal run's error is well below
    let ideal = load("exp-lissajous-0.5", &[], PlantKind::Rigid)
        .run()
        .unwrap()
        .summary;
    assert!(
        b > 1.3 * ideal.mean_load_error_m,
        "{b} vs ideal {}",
        ideal.mean_load_error_m
    );
}

#[test]
fn the_monte_carlo_is_reproducible_from_its_seed() {
    let dir = std::env::temp_dir().join(format!("qsls-realism-{}", std::process::id()));
    let overrides = Overrides {
        plant: Some(PlantKind::Rigid),
        ..Default::default()
    };
    let only = vec!["exp-tether-offset".to_string()];
    let study = |seed| match qsls::realism_study::study(
        &dir,
        &overrides,
        &[],
        &only,
        3,
        seed,
        false,
        false,
    )
    .unwrap()
    {
        qsls::realism_study::Studied::Complete(rows) => rows,
        qsls::realism_study::Studied::Interrupted { .. } => panic!("no stop was asked for"),
    };
    let (a, b, c) = (study(7), study(7), study(8));
    let band = |x: &Vec<qsls::realism_study::StudyRow>| {
        let b = x[0].band.clone().unwrap();
        (b.p5, b.median, b.p95, b.failures)
    };
    assert_eq!(band(&a), band(&b));
    assert_ne!(band(&a), band(&c));
    assert_eq!(a[0].cases.len(), 10); // ideal, 8 effects, all
    assert!(dir.join("exp-tether-offset/realism.png").is_file());
    // a draw stays inside the ranges
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1);
    for _ in 0..100 {
        let (r, quad, load) = Realism::draw(&mut rng);
        let g = &qsls::realism::LAB_RANGES;
        assert!(
            g.mocap_latency_s.lo <= r.mocap_latency_s && r.mocap_latency_s <= g.mocap_latency_s.hi
        );
        assert!(g.drag_quad_kg_m.lo <= quad && quad <= g.drag_quad_kg_m.hi);
        assert!(g.drag_load_kg_m.lo <= load && load <= g.drag_load_kg_m.hi);
        r.validate().unwrap();
    }
}

#[test]
fn a_bad_realism_is_refused_by_name() {
    let err = scenario::load_with("hover", &["realism=\"lub\"".into()], &Overrides::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("ideal or lab"), "{err}");
    // a profile by name, then one of its values changed
    let s = scenario::load_with(
        "hover",
        &["realism=\"lab\"".into(), "realism.drag=false".into()],
        &Overrides::default(),
    )
    .unwrap();
    assert!(!s.realism.drag);
    assert_eq!(s.realism.mocap_latency_s, Realism::lab().mocap_latency_s);
    // the linearisation is of the ideal loop, and says so
    let err = qsls::stability::analyse(&s).unwrap_err();
    assert!(err.contains("ideal loop"), "{err}");
    let err = scenario::load_with(
        "hover",
        &["realism.mocap_latency_s=-1".into()],
        &Overrides::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("realism.mocap_latency_s"), "{err}");
}
