//! The paper's simulation results (Sec. VI) held by the analytic plant: each test runs a
//! built-in scenario and checks it against bounds set from the paper's figures.

use qsls::runner::Summary;
use qsls::scenario;

fn run(name: &str, sets: &[&str]) -> (Summary, f64) {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let out = scenario::load(name, &sets)
        .expect("scenario loads")
        .run()
        .expect("plant builds");
    let end_error = out.samples.last().unwrap().load_error;
    (out.summary, end_error)
}

fn assert_healthy(s: &Summary) {
    assert!(
        !s.diverged,
        "{} diverged: {:?}",
        s.scenario, s.divergence_reason
    );
    assert!(
        s.min_tension_n > 0.0,
        "{}: cable went slack ({} N)",
        s.scenario,
        s.min_tension_n
    );
}

/// Every UDE off: the law's two and the disturbance-aware derivative model's two.
const NO_UDE: [&str; 4] = [
    "controller.gains.k_l=0",
    "controller.gains.k_c=0",
    "controller.gains.k_x=0",
    "controller.gains.k_y=0",
];

#[test]
fn lissajous_with_disturbances_is_within_the_papers_error_and_the_ude_buys_3x() {
    for v in ["0.5", "1.0"] {
        let speed = format!("trajectory.v_d={v}");
        let (ude, _) = run("sim-lissajous", &[&speed]);
        let (nominal, _) = run("sim-lissajous", &[&[speed.as_str()], &NO_UDE[..]].concat());
        assert_healthy(&ude);
        assert_healthy(&nominal);
        // paper 1.9 cm; docs/control-law.md §4.3's disturbance-aware derivatives bring it under 1 cm
        assert!(
            ude.mean_load_error_m <= 0.010,
            "v_d={v}: mean load error {} m (paper 1.9 cm)",
            ude.mean_load_error_m
        );
        assert!(ude.max_feasibility_p < 1.0);
        let gain = nominal.mean_load_error_m / ude.mean_load_error_m;
        assert!(
            gain >= 3.0,
            "v_d={v}: the UDE improves the error only {gain:.2}x"
        );
    }
}

#[test]
fn line_with_disturbances_is_within_bounds_and_the_ude_buys_3x() {
    let (ude, _) = run("sim-line", &[]);
    let (nominal, _) = run("sim-line", &NO_UDE);
    assert_healthy(&ude);
    assert_healthy(&nominal);
    // paper 0.6 cm; 1.28 cm with the disturbance-free derivative model
    assert!(
        ude.mean_load_error_m <= 0.010,
        "mean load error {} m",
        ude.mean_load_error_m
    );
    assert!(ude.mean_quad_error_m.is_finite() && ude.mean_quad_error_m > 0.0);
    let gain = nominal.mean_load_error_m / ude.mean_load_error_m;
    assert!(gain >= 3.0, "the UDE improves the error only {gain:.2}x");
}

/// Remark 4: without disturbance the tracking error converges (to the sampling residual).
#[test]
fn without_disturbance_the_error_converges_below_a_tenth_of_a_millimetre() {
    for name in ["sim-lissajous-nodist", "sim-line-nodist"] {
        let (s, end) = run(name, &[]);
        assert_healthy(&s);
        assert!(
            s.mean_load_error_m <= 1e-4,
            "{name}: mean {} m",
            s.mean_load_error_m
        );
        assert!(end < 1e-3, "{name}: final error {end} m");
    }
}

/// docs/control-law.md §4.4: derivatives taken the paper's way (nominal part, estimation errors zero) make
/// the loop unstable at the paper's gains. A guard that the corrected derivatives are in use.
#[test]
fn paper_printed_derivative_definition_diverges() {
    let (s, _) = run(
        "sim-lissajous-nodist",
        &["controller.options.derivatives=paper-nominal"],
    );
    assert!(
        s.diverged,
        "the paper's derivative variant did not diverge: {s:?}"
    );
    assert!(s.diverged_at_s.unwrap() < 10.0);
}

/// (20)'s coefficient `k_n` on `n_d` is Lyapunov-valid too: it must also converge.
#[test]
fn k_n_cable_feedforward_variant_also_converges() {
    let (s, _) = run(
        "sim-lissajous-nodist",
        &["controller.options.cable_feedforward=k-n"],
    );
    assert_healthy(&s);
    assert!(s.mean_load_error_m <= 1e-4);
}

/// The baseline kinds are the laws they name (a run labelled `nominal` must fly without UDEs).
#[test]
fn baseline_controller_kinds_are_the_laws_they_name() {
    let (a, _) = run("sim-line", &["controller.kind=\"nominal\""]);
    let (b, _) = run("sim-line", &NO_UDE);
    assert_eq!(a.controller, "nominal");
    assert_eq!(a.mean_load_error_m, b.mean_load_error_m);
    let (c, _) = run("sim-lissajous-nodist", &["controller.kind=\"ude-paper\""]);
    assert_eq!(c.controller, "ude-paper");
    assert!(c.diverged);
}
