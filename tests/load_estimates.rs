//! The law's online estimates of the load (docs/control-law.md §9, §10) against the truth the
//! plant was given: the cable length from the measured positions, the load mass from the
//! measured motion and the delivered thrust; and the mass estimate's hold where the motion does
//! not tell the mass.

use qsls::runner::Sample;
use qsls::scenario;

fn run(name: &str, sets: &[&str]) -> Vec<Sample> {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let out = scenario::load(name, &sets).unwrap().run().unwrap();
    assert!(
        !out.summary.diverged,
        "{name}: {:?}",
        out.summary.divergence_reason
    );
    out.samples
}

fn at(samples: &[Sample], t: f64) -> &controller::types::UdeTerms {
    let s = samples
        .iter()
        .find(|s| s.t >= t - 1e-9)
        .expect("a sample at t");
    s.diagnostics.law.ude().expect("the UDE law's terms")
}

#[test]
fn a_wrong_told_mass_and_length_converge_to_the_truth_within_20_s() {
    let samples = run(
        "sim-lissajous-nodist",
        &[
            "plant.model.m_l=0.05",
            "controller.model.m_l=0.03",
            "plant.model.ell=0.55",
            "controller.model.ell=0.6",
        ],
    );
    for t in [20.0, 40.0, 60.0] {
        let u = at(&samples, t);
        assert!(
            (u.m_l - 0.05).abs() < 0.05 * 0.05,
            "m_L at {t} s: {}",
            u.m_l
        );
        assert!(
            u.ell_measured && (u.ell - 0.55).abs() < 1e-3,
            "l at {t} s: {}",
            u.ell
        );
    }
    // before its warm-up the law uses the told values
    let u = at(&samples, 0.0);
    assert_eq!((u.m_l, u.ell, u.ell_measured), (0.03, 0.6, false));
}

#[test]
fn a_steady_sideways_force_in_hover_does_not_move_the_mass_estimate() {
    // hover-force: 0.03 N on the load along x, the controller told the true 0.05 kg
    let samples = run("hover-force", &[]);
    for s in &samples {
        let u = s.diagnostics.law.ude().unwrap();
        assert!(
            (u.m_l - 0.05).abs() < 0.05 * 0.05,
            "m_L at {} s: {}",
            s.t,
            u.m_l
        );
    }
}

#[test]
fn a_hover_holds_a_wrong_mass_estimate_exactly() {
    // nothing in a hover tells the mass (a steady force would look the same): the estimate holds
    let samples = run(
        "hover",
        &["controller.model.m_l=0.03", "disturbance.brownian=true"],
    );
    for s in &samples {
        assert_eq!(s.diagnostics.law.ude().unwrap().m_l, 0.03, "at {} s", s.t);
    }
}

#[test]
fn told_sources_keep_the_told_values() {
    let samples = run(
        "sim-lissajous-nodist",
        &[
            "controller.model.m_l=0.03",
            "plant.model.ell=0.55",
            "controller.options.load_mass=\"told\"",
            "controller.options.cable_length=\"told\"",
        ],
    );
    for s in &samples {
        let u = s.diagnostics.law.ude().unwrap();
        assert_eq!((u.m_l, u.ell, u.ell_measured), (0.03, 0.6, false));
    }
}
