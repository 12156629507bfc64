//! `qsls sweep`: seeded, reproducible, parameters drawn in their ranges, failures counted.

use qsls::scenario::Overrides;
use qsls::sweep::{Vary, sweep};

#[test]
fn sweep_is_reproducible_draws_in_range_and_counts_failures() {
    let vary: Vec<Vary> = vec!["plant.model.m_l=0.04..0.06".parse().unwrap()];
    let sets = vec!["duration_s=10".to_string(), "window_s=[5,10]".to_string()];
    let a = sweep(
        "sim-lissajous",
        6,
        &vary,
        &sets,
        &Overrides::default(),
        3,
        false,
    )
    .unwrap();
    let b = sweep(
        "sim-lissajous",
        6,
        &vary,
        &sets,
        &Overrides::default(),
        3,
        false,
    )
    .unwrap();
    assert_eq!(a.stats.failures, 0);
    for (x, y) in a.runs.iter().zip(&b.runs) {
        assert_eq!(
            x.mean_load_error_m, y.mean_load_error_m,
            "same seed, same run"
        );
        assert!(x.values[0] >= 0.04 && x.values[0] <= 0.06);
    }
    let seeds: std::collections::HashSet<u64> = a.runs.iter().map(|r| r.seed).collect();
    assert_eq!(seeds.len(), 6, "every run has its own disturbance seed");
    assert!(a.stats.median_mean_load_error_m <= a.stats.p95_mean_load_error_m);
    assert!(a.stats.p95_mean_load_error_m <= a.stats.max_mean_load_error_m);
    // the paper's printed derivatives diverge: every run fails, and says which seed
    let c = sweep(
        "sim-lissajous",
        2,
        &[],
        &[
            "controller.kind=\"ude-paper\"".into(),
            "duration_s=10".into(),
            "window_s=[5,10]".into(),
        ],
        &Overrides::default(),
        3,
        false,
    )
    .unwrap();
    assert_eq!(c.stats.failures, 2);
    assert_eq!(c.stats.failed_seeds.len(), 2);
    assert!("m_l=0.1..0.05".parse::<Vary>().is_err() && "m_l".parse::<Vary>().is_err());
}
