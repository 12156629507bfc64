//! `Controller::save_state` / `restore_state`: a restored controller continues bit-identically,
//! for every law; another law's state, another version or a truncated state is refused and
//! leaves the controller as it was.

use controller::math::exp_so3;
use controller::trajectory::{ConstantSpeed, Viviani};
use controller::{Choice, Controller, LawKind, LawSpec, Measurement, Trajectory};
use nalgebra::Vector3;

/// A measurement that moves (so every filter and differentiator has state).
fn measurement(t: f64) -> Measurement {
    let p_l = Vector3::new(0.5 - 0.1 * t, 0.02 * t.sin(), -1.0 + 0.01 * t);
    let n = Vector3::new(0.05 * (2.0 * t).sin(), 0.03 * t.cos(), -1.0).normalize();
    Measurement {
        load_position: p_l,
        load_velocity: Vector3::new(-0.1, 0.02 * t.cos(), 0.01),
        quad_position: p_l + n * 0.6,
        quad_velocity: Vector3::new(-0.1 + 0.06 * (2.0 * t).cos(), 0.0, 0.01),
        attitude: exp_so3(&Vector3::new(0.02 * t.sin(), -0.01, 0.1 * t)),
    }
}

fn run(c: &mut dyn Controller, from: usize, to: usize) -> Vec<u64> {
    let traj = ConstantSpeed::new(Viviani, 0.5, Vector3::zeros());
    (from..to)
        .flat_map(|i| {
            let t = i as f64 * 1e-3;
            let out = c.update(t, &measurement(t), &traj.sample(t)).unwrap();
            [
                out.command.thrust,
                out.command.body_rates.x,
                out.command.body_rates.z,
            ]
        })
        .map(f64::to_bits)
        .collect()
}

#[test]
fn every_law_restored_from_its_saved_state_continues_bit_identically() {
    for &kind in LawKind::ALL {
        let spec = LawSpec::of(kind);
        let mut a = spec.build();
        run(a.as_mut(), 0, 300);
        let saved = a.save_state();
        let expected = run(a.as_mut(), 300, 600);
        let mut b = spec.build();
        b.restore_state(&saved).unwrap();
        assert!(
            run(b.as_mut(), 300, 600) == expected,
            "{kind}: restored run differs"
        );
        // and a fresh controller is not the same where the law has memory (the UDE filters, the
        // differentiator): the state carried something. (`nominal`'s filters have zero gains
        // and the geometric law keeps only the time.)
        if !matches!(kind, LawKind::Geometric | LawKind::Nominal) {
            let mut fresh = spec.build();
            assert!(
                run(fresh.as_mut(), 300, 600) != expected,
                "{kind}: no state carried"
            );
        }
    }
}

#[test]
fn another_laws_state_another_version_or_a_truncated_state_is_refused_and_changes_nothing() {
    let mut ude = LawSpec::of(LawKind::Ude).build();
    run(ude.as_mut(), 0, 100);
    let before = ude.save_state();
    let geometric = LawSpec::of(LawKind::Geometric).build().save_state();
    let e = ude.restore_state(&geometric).unwrap_err();
    assert!(e.contains("'geometric' law, not of 'ude'"), "{e}");
    // the version follows the law's name; a state of format 1 (before the cable-length and
    // load-mass estimates) is refused by name
    let mut v1 = before.clone();
    let at = 4 + "ude".len();
    v1[at..at + 4].copy_from_slice(&1u32.to_le_bytes());
    let e = ude.restore_state(&v1).unwrap_err();
    assert!(
        e.contains("format version 1; this build reads only version 5"),
        "{e}"
    );
    let e = ude.restore_state(&before[..before.len() - 3]).unwrap_err();
    assert!(e.contains("truncated"), "{e}");
    let mut longer = before.clone();
    longer.push(0);
    assert!(ude.restore_state(&longer).unwrap_err().contains("trailing"));
    assert_eq!(
        ude.save_state(),
        before,
        "a refused restore changed the state"
    );
}
