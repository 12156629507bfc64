//! The four UDEs of the law between updates (docs/control-law.md §5): the law's `Δ̂_L`, `Δ̂_C`
//! (14) and the disturbance-aware model's constants `c_L`, `c_C`, each `Δ̂ = G * (ẏ - a)` with
//! `G(s) = k/(s + k)`, stepped exactly over a period.

use crate::params::Gains;
use nalgebra::Vector3;

/// The four UDEs between updates.
///
/// Each estimator has the form `Δ̂ = G * (ẏ - a)` with `G(s) = k/(s + k)`:
/// - the load UDE with `y = v_L`, `a = F_xd/m_L + g e3` (16), gain `k_L`;
/// - the cable UDE with `y = S(n)ω`, `a = S(ṅ)ω - Π(n)τ_x` (docs/control-law.md §3,
///   `Δ_C = S(n)ω̇ + Π(n)τ_x`), gain `k_C`;
/// - the disturbance-aware model's load constant `c_L = G_X * (Δ_Lx - a_L)`: `y = v_L`,
///   `a = T_x n/m_L + g e3 + a_L` with the measured attitude-error part
///   `a_L = -n nᵀ Π(r) F_x/(m_L + m_Q)`, gain `k_X`;
/// - its cable constant `c_C = G_Y * (Δ_C - S(n) a_C)`: `y = S(n)ω`,
///   `a = S(ṅ)ω - Π(n)τ_x + S(n) a_C` with `a_C = -S(n) Π(r) F_x/(m_Q ℓ)`, gain `k_Y`.
///
/// The paper realises them without differentiating `y` through `Δ̂ = k (y + ϖ)`,
/// `ϖ̇ = -k ϖ - k y - a`.
///
/// Between samples, `a` is held and `y` is taken linear between its two measured samples (a
/// first-order hold, so the measured increment of `y` enters exactly):
/// `Δ̂⁺ = e^{-kh} Δ̂ + (1 - e^{-kh}) ((y⁺ - y)/h - a)`. Holding `y` as well would bias `Δ̂` by
/// `≈ k ẏ h/2` (0.8 mm of steady load error on the Lissajous at 1 kHz).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UdeFilters {
    /// Time of the last update [s].
    pub t: f64,
    /// `Δ̂_L` [m/s²] and `Δ̂_C` [rad/s²] at `t`.
    pub delta_l: Vector3<f64>,
    pub delta_c: Vector3<f64>,
    /// `y_L = v_L` [m/s] and `y_C = S(n)ω` [rad/s] measured at `t`.
    pub y_l: Vector3<f64>,
    pub y_c: Vector3<f64>,
    /// `a_L` [m/s²] and `a_C` [rad/s²] held since `t`.
    pub a_l: Vector3<f64>,
    pub a_c: Vector3<f64>,
    /// The disturbance-aware model's constants `c_L` [m/s²] and `c_C` [rad/s²] at `t`.
    pub c_l: Vector3<f64>,
    pub c_c: Vector3<f64>,
    /// Their filters' `a` [m/s²], [rad/s²] at `t`, and its rate along the model [m/s³],
    /// [rad/s³]: these two filters hold `a` linear over the step (see [`UdeFilters::advance`]).
    pub a_x: Vector3<f64>,
    pub a_y: Vector3<f64>,
    pub a_x_rate: Vector3<f64>,
    pub a_y_rate: Vector3<f64>,
}

/// One step of `Δ̂ = G * (ẏ - a)`, `G = k/(s+k)`, over `h ≥ 0` with `a` held and `y` linear.
fn ude_step(
    delta: &Vector3<f64>,
    y0: &Vector3<f64>,
    y1: &Vector3<f64>,
    a: &Vector3<f64>,
    k: f64,
    h: f64,
) -> Vector3<f64> {
    let c = -(-k * h).exp_m1(); // 1 - e^{-kh}
    let dy_gain = if h > 0.0 { c / h } else { k }; // (1 - e^{-kh})/h, → k as h → 0
    delta * (1.0 - c) + (y1 - y0) * dy_gain - a * c
}

/// [`ude_step`] with `a` linear over the step, `a(s) = a0 + a1 s`:
/// `Δ̂⁺ = e^{-kh} Δ̂ + (1 - e^{-kh})(y⁺ - y)/h - (1 - e^{-kh}) a0 - (h - (1 - e^{-kh})/k) a1`.
fn ude_step_linear(
    delta: &Vector3<f64>,
    y0: &Vector3<f64>,
    y1: &Vector3<f64>,
    a0: &Vector3<f64>,
    a1: &Vector3<f64>,
    k: f64,
    h: f64,
) -> Vector3<f64> {
    let c = -(-k * h).exp_m1();
    // ∫_0^h k e^{-k(h-s)} s ds = h - c/k, → 0 as k → 0
    let ramp = if k > 0.0 { h - c / k } else { 0.0 };
    ude_step(delta, y0, y1, a0, k, h) - a1 * ramp
}

/// `ϖ = Δ̂/k - y`, the paper's filter state (any `Δ̂` is 0 when `k = 0`).
pub(super) fn varpi(delta: &Vector3<f64>, y: &Vector3<f64>, k: f64) -> Vector3<f64> {
    if k > 0.0 { delta / k - y } else { -y }
}

impl UdeFilters {
    /// Numbers in [`UdeFilters::vectors`].
    pub const LEN: usize = 36;

    /// Every vector field, in declaration order (`t` excluded).
    pub fn vectors(&self) -> [Vector3<f64>; 12] {
        [
            self.delta_l,
            self.delta_c,
            self.y_l,
            self.y_c,
            self.a_l,
            self.a_c,
            self.c_l,
            self.c_c,
            self.a_x,
            self.a_y,
            self.a_x_rate,
            self.a_y_rate,
        ]
    }

    /// The filters last updated at `t` from [`UdeFilters::vectors`]' values, in its order.
    pub fn from_vectors(t: f64, v: [Vector3<f64>; 12]) -> Self {
        let [
            delta_l,
            delta_c,
            y_l,
            y_c,
            a_l,
            a_c,
            c_l,
            c_c,
            a_x,
            a_y,
            a_x_rate,
            a_y_rate,
        ] = v;
        UdeFilters {
            t,
            delta_l,
            delta_c,
            y_l,
            y_c,
            a_l,
            a_c,
            c_l,
            c_c,
            a_x,
            a_y,
            a_x_rate,
            a_y_rate,
        }
    }

    /// Names of [`UdeFilters::vectors`], for reports.
    pub const NAMES: [&'static str; 12] = [
        "delta_l", "delta_c", "y_l", "y_c", "a_l", "a_c", "c_l", "c_c", "a_x", "a_y", "a_x_rate",
        "a_y_rate",
    ];

    /// Filters started at `t` with all four estimates zero (`ϖ(0) = -y(0)`).
    pub fn start(t: f64, y_l: &Vector3<f64>, y_c: &Vector3<f64>) -> Self {
        let zero = Vector3::zeros();
        UdeFilters {
            t,
            delta_l: zero,
            delta_c: zero,
            y_l: *y_l,
            y_c: *y_c,
            a_l: zero,
            a_c: zero,
            c_l: zero,
            c_c: zero,
            a_x: zero,
            a_y: zero,
            a_x_rate: zero,
            a_y_rate: zero,
        }
    }

    /// The filters at time `t` given the new measurements `y_l = v_L`, `y_c = S(n)ω`.
    pub fn advance(&self, t: f64, y_l: &Vector3<f64>, y_c: &Vector3<f64>, k: &Gains) -> Self {
        let h = t - self.t;
        let (yl0, yc0) = (&self.y_l, &self.y_c);
        UdeFilters {
            t,
            delta_l: ude_step(&self.delta_l, yl0, y_l, &self.a_l, k.k_l, h),
            delta_c: ude_step(&self.delta_c, yc0, y_c, &self.a_c, k.k_c, h),
            y_l: *y_l,
            y_c: *y_c,
            a_l: self.a_l,
            a_c: self.a_c,
            c_l: ude_step_linear(&self.c_l, yl0, y_l, &self.a_x, &self.a_x_rate, k.k_x, h),
            c_c: ude_step_linear(&self.c_c, yc0, y_c, &self.a_y, &self.a_y_rate, k.k_y, h),
            a_x: self.a_x,
            a_y: self.a_y,
            a_x_rate: self.a_x_rate,
            a_y_rate: self.a_y_rate,
        }
    }
}
