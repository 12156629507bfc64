//! The discrete UDE realisation against the closed-form `Δ̂ = G * (ẏ - a)`, `G = k/(s+k)`.

use controller::Gains;
use controller::ude::UdeFilters;
use nalgebra::Vector3;

/// For `y = A sin(ωt)`, `a = c` constant, `Δ̂(0) = 0`: `Δ̂' = k(Aω cos ωt - c - Δ̂)`, so
/// `Δ̂(t) = kAω/(k²+ω²) (k cos ωt + ω sin ωt - k e^{-kt}) - c (1 - e^{-kt})`.
fn exact(t: f64, amp: f64, w: f64, c: f64, k: f64) -> f64 {
    k * amp * w / (k * k + w * w) * (k * (w * t).cos() + w * (w * t).sin() - k * (-k * t).exp())
        - c * (1.0 - (-k * t).exp())
}

fn max_error(h: f64) -> f64 {
    let (amp, w, c, k) = (0.3, 2.0, 0.7, 10.0);
    let y = |t: f64| Vector3::new(amp * (w * t).sin(), 0.0, 0.0);
    let mut f = UdeFilters::start(0.0, &y(0.0), &y(0.0));
    let a = Vector3::new(c, 0.0, 0.0);
    (f.a_l, f.a_c, f.a_x, f.a_y) = (a, a, a, a);
    let gains = Gains {
        k_l: k,
        k_c: k,
        k_x: k,
        k_y: k,
        ..Gains::default()
    };
    let mut worst = 0.0_f64;
    for i in 1..=(5.0 / h) as usize {
        let t = i as f64 * h;
        f = f.advance(t, &y(t), &y(t), &gains);
        worst = worst.max((f.delta_l.x - exact(t, amp, w, c, k)).abs());
        // the law's two UDEs and the disturbance-aware model's two share one discretisation
        assert_eq!(f.delta_l, f.delta_c);
        assert_eq!(f.delta_l, f.c_l);
        assert_eq!(f.delta_l, f.c_c);
    }
    worst
}

#[test]
fn ude_reproduces_the_filtered_lumped_term() {
    let (e1, e2) = (max_error(1e-3), max_error(5e-4));
    // amplitude of Δ̂ is ~0.7: a 1 kHz realisation is good to 1e-5 of it, and second order.
    assert!(e1 < 1e-5, "max error {e1:e} at h = 1 ms");
    let order = (e1 / e2).log2();
    assert!(
        order > 1.8,
        "convergence order {order} (errors {e1:e}, {e2:e})"
    );
}

#[test]
fn ude_with_zero_gain_estimates_nothing() {
    let mut f = UdeFilters::start(0.0, &Vector3::zeros(), &Vector3::zeros());
    let a = Vector3::new(1.0, 2.0, 3.0);
    (f.a_l, f.a_c, f.a_x, f.a_y) = (a, a, a, a);
    let off = Gains {
        k_l: 0.0,
        k_c: 0.0,
        k_x: 0.0,
        k_y: 0.0,
        ..Gains::default()
    };
    let g = f.advance(0.01, &Vector3::x(), &Vector3::y(), &off);
    for estimate in [g.delta_l, g.delta_c, g.c_l, g.c_c] {
        assert_eq!(estimate, Vector3::zeros());
    }
}
