//! `qsls validate`: the paper's experiments as scenarios, held to the paper's numbers.

use controller::{Choice, LawKind};
use qsls::scenario::Overrides;
use qsls::validate::{Options, validate};

#[test]
fn validation_holds_the_papers_experimental_results_and_comparison_and_writes_the_report() {
    let dir = std::env::temp_dir().join(format!("qsls-validate-{}", std::process::id()));
    let options = Options {
        compare: true,
        ..Options::default()
    };
    let report = validate(&dir, &Overrides::default(), &options).expect("validation runs");
    assert!(report.all_ran(), "a scenario diverged");
    let row = |name: &str| {
        report
            .rows
            .iter()
            .find(|r| r.summary.scenario == name)
            .unwrap_or_else(|| panic!("no row {name}"))
    };
    for (name, bound) in [
        ("exp-lissajous-0.5", 0.0301),
        ("exp-lissajous-1.0", 0.0736),
        ("exp-tether-offset", 0.036),
        ("exp-cable-length", 0.066),
    ] {
        let r = row(name);
        assert!(
            r.summary.mean_load_error_m <= bound,
            "{name}: {} > {bound}",
            r.summary.mean_load_error_m
        );
        let cross = r
            .cross
            .as_ref()
            .expect("MuJoCo runs are cross-checked on the rigid plant");
        let (a, b) = (r.summary.mean_load_error_m, cross.mean_load_error_m);
        assert!(
            (a - b).abs() <= 0.1 * b || (a - b).abs() <= 0.002,
            "{name}: MuJoCo {a} vs rigid {b}"
        );
    }
    for name in ["exp-strikes", "exp-wind", "hover-force"] {
        let r = row(name);
        assert!(!r.checks.is_empty());
        for c in &r.checks {
            assert!(c.passed, "{name}: {} failed ({})", c.name, c.detail);
        }
    }
    // --compare: every baseline on every scenario, and the paper's comparative claim on its
    // experiment: the UDE's error is below each baseline's (a divergence counts as worse).
    for r in &report.rows {
        let kinds: Vec<&str> = r.compare.iter().map(|(k, _)| k.name()).collect();
        assert_eq!(
            kinds,
            [
                "ude-disturbance-free",
                "nominal",
                "ude-numdiff",
                "ude-paper",
                "geometric"
            ]
        );
        for (k, s) in &r.compare {
            assert_eq!(s.controller, k.name());
        }
        // every law is a column: the row's own and its baselines are LawKind::ALL
        let mut all: Vec<&str> = vec![r.summary.controller.as_str()];
        all.extend(kinds.iter().copied());
        let every: Vec<&str> = LawKind::ALL.iter().map(|k| k.name()).collect();
        assert_eq!(all, every, "validate --compare must fly every law");
    }
    // (the same law with the other derivative model is not one of the paper's baselines: it
    // does better here, see docs/validation.md)
    for name in ["exp-lissajous-0.5", "exp-lissajous-1.0"] {
        let r = row(name);
        let baselines = r
            .compare
            .iter()
            .filter(|(k, _)| *k != LawKind::UdeDisturbanceFree);
        for (k, s) in baselines {
            assert!(
                // (2.5: `nominal` keeps the load-mass estimate, which takes up most of the
                // wrong mass these experiments are told, so only the UDEs' share is left to it)
                s.diverged || s.mean_load_error_m > 2.5 * r.summary.mean_load_error_m,
                "{name}: {} {} m vs ude {} m",
                k.name(),
                s.mean_load_error_m,
                r.summary.mean_load_error_m
            );
        }
    }
    // --compare also turns back each of the default law's options (docs/control-law.md §11):
    // a column each, a run each on every scenario, and the variants differ from the default
    // where the option matters (the measured attitude on the 100 Hz experiments, the told mass where
    // the law is told a wrong one)
    let table = qsls::validate::table(&report);
    for (name, _) in qsls::validate::VARIANTS {
        assert!(
            table.lines().next().unwrap().contains(name),
            "no column {name}"
        );
    }
    for r in &report.rows {
        assert_eq!(
            r.variants.iter().map(|v| v.0).collect::<Vec<_>>(),
            (0..qsls::validate::VARIANTS.len()).collect::<Vec<_>>(),
            "{}",
            r.summary.scenario
        );
    }
    let mean = |name: &str, i: usize| row(name).variants[i].1.mean_load_error_m;
    assert!(mean("exp-wind", 0) != row("exp-wind").summary.mean_load_error_m);
    let column = |name: &str| {
        qsls::validate::VARIANTS
            .iter()
            .position(|v| v.0 == name)
            .unwrap()
    };
    let default = |name: &str| row(name).summary.mean_load_error_m;
    // (the motion-capture velocities as they come instead of the law's observer,
    // docs/control-law.md §13: measured 17.98 mm against 1.73)
    let i = column("ude, velocities measured");
    assert!(mean("exp-lissajous-1.0", i) > 5.0 * default("exp-lissajous-1.0"));
    // (told the wrong 0.03 kg instead of estimating it: measured 35.02 mm against 1.73)
    let i = column("ude, mass told");
    assert!(mean("exp-lissajous-1.0", i) > 5.0 * default("exp-lissajous-1.0"));
    // (the strikes fed to the UDEs, §13: measured 44.72 mm against 32.97)
    let i = column("ude, jumps into the UDEs");
    assert!(mean("exp-strikes", i) > 1.2 * default("exp-strikes"));
    // (the mass estimate's moves not handed over, §10: measured 0.494 mm against 0.402)
    let i = column("ude, mass without handover");
    assert!(mean("exp-cable-length", i) > 1.1 * default("exp-cable-length"));
    assert_eq!(row("exp-strikes").checks.len(), 4);
    // 2 signs, 2 estimates within 10 % of the external-force part, 4 recoveries
    assert_eq!(row("exp-wind").checks.len(), 8);
    assert_eq!(row("hover-force").checks.len(), 1);
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(md.contains("| exp-wind |") && md.contains("Cross-check"));
    assert!(
        md.contains("| geometric |"),
        "report has no geometric column"
    );
    for name in ["exp-wind", "sim-lissajous"] {
        for p in ["error", "cable", "estimates", "commands", "path"] {
            let f = dir.join(name).join(format!("{p}.png"));
            let bytes = std::fs::read(&f).unwrap_or_else(|_| panic!("{} missing", f.display()));
            assert_eq!(&bytes[1..4], b"PNG");
        }
    }
    // the report with its runs and plots is about 290 MB: gone when the test passes (kept for
    // inspection where an assertion fails)
    std::fs::remove_dir_all(&dir).ok();
}
