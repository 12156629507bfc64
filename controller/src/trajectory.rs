//! Load reference trajectories `p_d(t)` with exact time derivatives of orders 0..=5.
//!
//! All positions are in the paper's inertial frame (metres, `e3` pointing down). The
//! controller needs `p_d` up to its 5th derivative (docs/control-law.md §2: `ṙ_d`, and so `ω_Q`, need
//! `p_d^(5)`), so every trajectory returns all six.
//!
//! To add your own, implement [`Trajectory`]; for a curve `c(γ)` flown at constant speed,
//! implement the smaller [`SpaceCurve`] and wrap it in [`ConstantSpeed`].

use crate::jet::{Jet, VJet};
use crate::math::e3;
use crate::params::ModelParams;
use nalgebra::Vector3;

/// Number of derivatives carried: orders 0..=5.
pub const DERIVS: usize = 6;
type TJet = Jet<DERIVS>;
type TVJet = VJet<DERIVS>;

/// `p_d(t)` and its time derivatives: `p[k]` is `p_d^(k)(t)` [m/s^k], inertial frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrajectoryPoint {
    pub p: [Vector3<f64>; DERIVS],
}

impl TrajectoryPoint {
    /// A motionless point.
    pub fn at_rest(position: Vector3<f64>) -> Self {
        let mut p = [Vector3::zeros(); DERIVS];
        p[0] = position;
        TrajectoryPoint { p }
    }
    /// True if every component is finite.
    pub fn is_finite(&self) -> bool {
        self.p.iter().all(|v| v.iter().all(|x| x.is_finite()))
    }
}

/// A load reference: `p_d(t)` with exact derivatives to order 5.
pub trait Trajectory: Send + Sync + std::fmt::Debug {
    /// `p_d(t)` and its derivatives at time `t` [s].
    fn sample(&self, t: f64) -> TrajectoryPoint;
}

/// Hold the load at `position` [m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hover {
    pub position: Vector3<f64>,
}

impl Trajectory for Hover {
    fn sample(&self, _t: f64) -> TrajectoryPoint {
        TrajectoryPoint::at_rest(self.position)
    }
}

/// A straight line at constant velocity: `p_d(t) = start + velocity t` (Sec. VI uses
/// `start = [0, 0, -1]`, `velocity = [0, 1, 0]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// `p_d(0)` [m].
    pub start: Vector3<f64>,
    /// `ṗ_d` [m/s].
    pub velocity: Vector3<f64>,
}

impl Trajectory for Line {
    fn sample(&self, t: f64) -> TrajectoryPoint {
        let mut pt = TrajectoryPoint::at_rest(self.start + self.velocity * t);
        pt.p[1] = self.velocity;
        pt
    }
}

/// A space curve `c(γ)` in a pseudo-time parameter `γ` [rad], evaluated on jets so that its
/// composition with `γ(t)` gives exact time derivatives.
pub trait SpaceCurve: Send + Sync + std::fmt::Debug {
    /// `c(γ)` [m], inertial frame.
    fn point(&self, gamma: &Jet<DERIVS>) -> VJet<DERIVS>;
    /// `∂c/∂γ` [m/rad] along the same jet.
    fn tangent(&self, gamma: &Jet<DERIVS>) -> VJet<DERIVS>;
    /// A period of `‖∂c/∂γ‖` in `γ` [rad] (used to tabulate arc length once).
    fn speed_period(&self) -> f64;
    /// `‖∂c/∂γ‖²` along a jet; override with a closed form where one is cheaper.
    fn speed_squared(&self, gamma: &Jet<DERIVS>) -> Jet<DERIVS> {
        self.tangent(gamma).norm_squared()
    }
    /// `‖∂c/∂γ‖` at a plain `γ` [m/rad].
    fn speed(&self, gamma: f64) -> f64 {
        self.speed_squared(&Jet::value_only(gamma)).value().sqrt()
    }
}

/// The spherical Lissajous (Viviani) curve of eq (26):
/// `c(γ) = [sin γ cos(γ-π), sin γ sin(γ-π), cos γ] = [-½ sin 2γ, -½(1 - cos 2γ), cos γ]`,
/// with `‖∂c/∂γ‖² = 1 + sin² γ`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viviani;

impl SpaceCurve for Viviani {
    fn point(&self, g: &TJet) -> TVJet {
        let (s2, c2) = (g.scale(2.0)).sin_cos();
        let (_, c1) = g.sin_cos();
        let one = TJet::constant(1.0);
        VJet::from_components(&s2.scale(-0.5), &(one - c2).scale(-0.5), &c1)
    }
    fn tangent(&self, g: &TJet) -> TVJet {
        let (s2, c2) = (g.scale(2.0)).sin_cos();
        let (s1, _) = g.sin_cos();
        VJet::from_components(&c2.scale(-1.0), &s2.scale(-1.0), &s1.scale(-1.0))
    }
    fn speed_period(&self) -> f64 {
        std::f64::consts::PI
    }
    fn speed_squared(&self, g: &TJet) -> TJet {
        let (s1, _) = g.sin_cos();
        s1 * s1 + TJet::constant(1.0)
    }
    fn speed(&self, g: f64) -> f64 {
        (1.0 + g.sin().powi(2)).sqrt()
    }
}

/// The curve of Sec. VII-B4 (cable-length test): `c(γ) = [sin γ, 2 sin(γ/2), -2.15 + cos γ]`,
/// with `‖∂c/∂γ‖² = 1 + cos²(γ/2)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FigureEight;

impl SpaceCurve for FigureEight {
    fn point(&self, g: &TJet) -> TVJet {
        let (s1, c1) = g.sin_cos();
        let (sh, _) = g.scale(0.5).sin_cos();
        VJet::from_components(&s1, &sh.scale(2.0), &(c1 + TJet::constant(-2.15)))
    }
    fn tangent(&self, g: &TJet) -> TVJet {
        let (s1, c1) = g.sin_cos();
        let (_, ch) = g.scale(0.5).sin_cos();
        VJet::from_components(&c1, &ch, &s1.scale(-1.0))
    }
    fn speed_period(&self) -> f64 {
        2.0 * std::f64::consts::PI
    }
    fn speed_squared(&self, g: &TJet) -> TJet {
        let (_, ch) = g.scale(0.5).sin_cos();
        ch * ch + TJet::constant(1.0)
    }
    fn speed(&self, g: f64) -> f64 {
        (1.0 + (0.5 * g).cos().powi(2)).sqrt()
    }
}

/// Intervals of the arc-length table over one speed period.
const ARC_TABLE_INTERVALS: usize = 256;
/// 8-point Gauss-Legendre nodes and weights on [-1, 1].
const GL8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329_0, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362_0),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362_0),
    (0.525_532_409_916_329_0, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

/// A [`SpaceCurve`] flown at constant speed `v_d`, starting at `γ(0) = 0`:
/// `p_d(t) = c(γ(t)) + offset`, with `γ̇ = v_d / ‖∂c/∂γ‖` (the paper's definition below (26)).
///
/// `γ(t)` is found by inverting the tabulated arc length (Gauss-Legendre, Newton), so sampling
/// is stateless; its derivatives follow from the autonomous ODE by jet recursion, exactly.
#[derive(Clone, Debug)]
pub struct ConstantSpeed<C: SpaceCurve> {
    pub curve: C,
    /// Speed along the curve `v_d` [m/s].
    pub speed: f64,
    /// Added to `c(γ)` [m].
    pub offset: Vector3<f64>,
    /// Cumulative arc length at `i · period / ARC_TABLE_INTERVALS` [m].
    arc_table: Vec<f64>,
    /// `γ` at arc lengths `i · L / ARC_TABLE_INTERVALS` over one period of length `L`
    /// (Newton's first guess, by cubic Hermite interpolation).
    inverse_table: Vec<f64>,
    /// `dγ/ds · L/ARC_TABLE_INTERVALS = (L/ARC_TABLE_INTERVALS)/‖∂c/∂γ‖` at those knots: the
    /// Hermite slopes, tabulated with them.
    inverse_slopes: Vec<f64>,
}

impl<C: SpaceCurve> ConstantSpeed<C> {
    pub fn new(curve: C, speed: f64, offset: Vector3<f64>) -> Self {
        let mut s = ConstantSpeed {
            curve,
            speed,
            offset,
            arc_table: Vec::new(),
            inverse_table: Vec::new(),
            inverse_slopes: Vec::new(),
        };
        let h = s.curve.speed_period() / ARC_TABLE_INTERVALS as f64;
        let mut acc = 0.0;
        s.arc_table.push(0.0);
        for i in 0..ARC_TABLE_INTERVALS {
            acc += s.arc_between(i as f64 * h, (i + 1) as f64 * h);
            s.arc_table.push(acc);
        }
        let length = acc;
        let ds = length / ARC_TABLE_INTERVALS as f64;
        let mut gamma = 0.0;
        for i in 0..=ARC_TABLE_INTERVALS {
            gamma = s.solve_arc(i as f64 * length / ARC_TABLE_INTERVALS as f64, gamma);
            s.inverse_table.push(gamma);
            s.inverse_slopes.push(ds / s.speed_at(gamma));
        }
        s
    }

    fn speed_at(&self, gamma: f64) -> f64 {
        self.curve.speed(gamma)
    }

    /// Newton's method on `arc_length(γ) = target` from `gamma`.
    fn solve_arc(&self, target: f64, mut gamma: f64) -> f64 {
        for _ in 0..50 {
            let step = (self.arc_length(gamma) - target) / self.speed_at(gamma);
            gamma -= step;
            if step.abs() <= 1e-15 * (1.0 + gamma.abs()) {
                break;
            }
        }
        gamma
    }

    fn arc_between(&self, a: f64, b: f64) -> f64 {
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        GL8.iter()
            .map(|(x, w)| w * self.speed_at(mid + half * x))
            .sum::<f64>()
            * half
    }

    /// Arc length from `γ = 0` to `gamma` [m].
    pub fn arc_length(&self, gamma: f64) -> f64 {
        let period = self.curve.speed_period();
        let per_period = self.arc_table[ARC_TABLE_INTERVALS];
        let q = (gamma / period).floor();
        let rem = gamma - q * period;
        let h = period / ARC_TABLE_INTERVALS as f64;
        let i = ((rem / h).floor() as usize).min(ARC_TABLE_INTERVALS - 1);
        q * per_period + self.arc_table[i] + self.arc_between(i as f64 * h, rem)
    }

    /// `γ(t)`: the solution of `arc_length(γ) = v_d t`.
    pub fn gamma_at(&self, t: f64) -> f64 {
        let target = self.speed * t;
        if target == 0.0 {
            return 0.0;
        }
        let (period, length) = (
            self.curve.speed_period(),
            self.arc_table[ARC_TABLE_INTERVALS],
        );
        let q = (target / length).floor();
        let u = (target - q * length) / length * ARC_TABLE_INTERVALS as f64;
        let i = (u.floor() as usize).min(ARC_TABLE_INTERVALS - 1);
        let (g0, g1) = (self.inverse_table[i], self.inverse_table[i + 1]);
        // Hermite interpolation with dγ/ds = 1/‖∂c/∂γ‖ at both knots.
        let (d0, d1) = (self.inverse_slopes[i], self.inverse_slopes[i + 1]);
        let x = u - i as f64;
        let (x2, x3) = (x * x, x * x * x);
        let guess = (2.0 * x3 - 3.0 * x2 + 1.0) * g0
            + (x3 - 2.0 * x2 + x) * d0
            + (-2.0 * x3 + 3.0 * x2) * g1
            + (x3 - x2) * d1;
        self.solve_arc(target, guess + q * period)
    }

    /// The jet of `γ(t)`: `γ̇ = v_d / ‖∂c/∂γ(γ)‖`, coefficient by coefficient.
    pub fn gamma_jet(&self, t: f64) -> TJet {
        let mut g = TJet::value_only(self.gamma_at(t));
        for k in 0..DERIVS - 1 {
            let rate = self
                .curve
                .speed_squared(&g)
                .sqrt()
                .recip()
                .scale(self.speed);
            g.c[k + 1] = rate.c[k] / (k + 1) as f64;
            g.len = k + 2;
        }
        g
    }
}

impl<C: SpaceCurve> Trajectory for ConstantSpeed<C> {
    fn sample(&self, t: f64) -> TrajectoryPoint {
        let p = self.curve.point(&self.gamma_jet(t)).add_const(self.offset);
        let mut out = TrajectoryPoint::at_rest(Vector3::zeros());
        for (k, v) in out.p.iter_mut().enumerate() {
            *v = p.deriv(k);
        }
        out
    }
}

/// `P(t)` of Definition 1, corrected (docs/control-law.md §6):
/// `P = m_Q/(m_Q+m_L) · ℓ ‖S(ň) p_d^(3)‖² / ‖g e3 - p̈_d‖³`, `ň = (p̈_d - g e3)/‖p̈_d - g e3‖`.
/// The cable stays taut along the error-free motion while `P < 1`.
pub fn feasibility_p(point: &TrajectoryPoint, model: &ModelParams) -> f64 {
    let a = point.p[2] - e3() * model.g;
    let an = a.norm();
    let n_check = a / an;
    let num = n_check.cross(&point.p[3]).norm_squared();
    model.m_q / (model.m_q + model.m_l) * model.ell * num / an.powi(3)
}

/// Definition 1 checked over `[t0, t1]` on a grid of step `dt`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Feasibility {
    /// `max P(t)` (must stay below 1).
    pub max_p: f64,
    /// `max e3ᵀ p̈_d` [m/s²] (must stay below `g`: the load cannot be pulled down).
    pub max_down_acceleration: f64,
    /// Both conditions hold.
    pub feasible: bool,
}

pub fn check_feasibility(
    traj: &dyn Trajectory,
    model: &ModelParams,
    t0: f64,
    t1: f64,
    dt: f64,
) -> Feasibility {
    let steps = ((t1 - t0) / dt).ceil().max(0.0) as usize;
    let mut max_p = 0.0_f64;
    let mut max_down = f64::NEG_INFINITY;
    for i in 0..=steps {
        let pt = traj.sample((t0 + i as f64 * dt).min(t1));
        max_p = max_p.max(feasibility_p(&pt, model));
        max_down = max_down.max(pt.p[2].z);
    }
    Feasibility {
        max_p,
        max_down_acceleration: max_down,
        feasible: max_p < 1.0 && max_down < model.g,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn assert_derivatives_match_finite_differences(traj: &dyn Trajectory, times: &[f64]) {
        let h = 1e-4;
        for &t in times {
            let p = traj.sample(t);
            let (pp, pm) = (traj.sample(t + h), traj.sample(t - h));
            for k in 0..DERIVS - 1 {
                let fd = (pp.p[k] - pm.p[k]) / (2.0 * h);
                let scale = 1.0 + p.p[k + 1].norm();
                assert!(
                    (fd - p.p[k + 1]).norm() < 1e-6 * scale,
                    "order {} at t={t}: jet {:?} fd {:?}",
                    k + 1,
                    p.p[k + 1],
                    fd
                );
            }
        }
    }

    #[test]
    fn lissajous_derivatives_match_finite_differences() {
        let traj = ConstantSpeed::new(Viviani, 1.0, Vector3::zeros());
        assert_derivatives_match_finite_differences(&traj, &[0.0, 0.37, 2.0, 13.1, 59.0]);
    }

    #[test]
    fn figure_eight_derivatives_match_finite_differences() {
        let traj = ConstantSpeed::new(FigureEight, 0.5, Vector3::new(0.1, 0.0, 0.0));
        assert_derivatives_match_finite_differences(&traj, &[0.0, 1.5, 7.7, 31.0]);
    }

    #[test]
    fn closed_form_speeds_match_the_tangent() {
        for g in [0.0, 0.3, 1.7, 4.0, -2.2] {
            let j = TJet::value_only(g);
            assert_relative_eq!(
                Viviani.speed(g),
                Viviani.tangent(&j).value().norm(),
                epsilon = 1e-15
            );
            assert_relative_eq!(
                FigureEight.speed(g),
                FigureEight.tangent(&j).value().norm(),
                epsilon = 1e-15
            );
        }
        let j = TJet::variable(0.7);
        for k in 0..DERIVS {
            assert_relative_eq!(
                Viviani.speed_squared(&j).c[k],
                Viviani.tangent(&j).norm_squared().c[k],
                epsilon = 1e-14
            );
        }
    }

    #[test]
    fn line_and_hover_derivatives_match_finite_differences() {
        let line = Line {
            start: Vector3::new(0.0, 0.0, -1.0),
            velocity: Vector3::new(0.0, 1.0, 0.0),
        };
        assert_derivatives_match_finite_differences(&line, &[0.0, 3.0]);
        assert_derivatives_match_finite_differences(
            &Hover {
                position: Vector3::x(),
            },
            &[1.0],
        );
    }

    #[test]
    fn constant_speed_curve_has_the_requested_speed() {
        for v in [0.5, 1.0] {
            let traj = ConstantSpeed::new(Viviani, v, Vector3::zeros());
            for t in [0.0, 1.1, 10.0, 45.3] {
                assert_relative_eq!(traj.sample(t).p[1].norm(), v, epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn arc_length_matches_brute_force_quadrature() {
        let traj = ConstantSpeed::new(Viviani, 1.0, Vector3::zeros());
        let gamma = 7.3;
        let n = 200_000;
        let h = gamma / n as f64;
        // composite Simpson on sqrt(1 + sin²γ)
        let f = |g: f64| (1.0 + g.sin().powi(2)).sqrt();
        let mut s = f(0.0) + f(gamma);
        for i in 1..n {
            s += f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        assert_relative_eq!(traj.arc_length(gamma), s * h / 3.0, epsilon = 1e-10);
        assert_relative_eq!(traj.arc_length(traj.gamma_at(12.5)), 12.5, epsilon = 1e-12);
    }

    #[test]
    fn lissajous_starts_where_the_design_says() {
        let traj = ConstantSpeed::new(Viviani, 0.5, Vector3::zeros());
        assert_relative_eq!(
            traj.sample(0.0).p[0],
            Vector3::new(0.0, 0.0, 1.0),
            epsilon = 1e-15
        );
    }

    #[test]
    fn paper_trajectories_are_feasible() {
        let model = ModelParams::default();
        for v in [0.5, 1.0] {
            let traj = ConstantSpeed::new(Viviani, v, Vector3::zeros());
            let f = check_feasibility(&traj, &model, 0.0, 60.0, 0.01);
            assert!(f.feasible && f.max_p > 0.0 && f.max_p < 0.1, "{f:?}");
        }
        // A hover has P = 0; an impossible downward acceleration is reported infeasible.
        let hover = Hover {
            position: Vector3::zeros(),
        };
        assert_eq!(check_feasibility(&hover, &model, 0.0, 1.0, 0.1).max_p, 0.0);
    }
}
