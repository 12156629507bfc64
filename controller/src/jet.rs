//! Truncated Taylor polynomials in time ("jets"): exact time derivatives by arithmetic.
//!
//! A jet of a signal `f(t)` stores the Taylor coefficients `c[k] = f^(k)(t) / k!` for
//! `k < len`. `len` counts how many coefficients are **known exactly**: an operation's result
//! is exact only as far as all its operands are, so `len` is the minimum of the operands'
//! (a time derivative loses one). A constant is exact to every order (`len = N`).
//!
//! This is how the controller gets `Ḟ_xd, F̈_xd, F⃛_xd, ω̇_d, ω̈_d, ṙ_d` exactly (docs/control-law.md §2):
//! it evaluates the control law on jets of its states and extends the state jets through the
//! model, until the outputs it needs are known (see `ude/mod.rs`). The trajectories use the same
//! arithmetic to get `p_d` to its 5th derivative through `γ(t)` (Faà di Bruno by arithmetic).

use nalgebra::Vector3;
use std::ops::{Add, Mul, Neg, Sub};

/// Scalar jet with capacity `N` coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet<const N: usize> {
    /// Taylor coefficients `f^(k)/k!`; entries at `k >= len` are meaningless.
    pub c: [f64; N],
    /// Number of exact coefficients.
    pub len: usize,
}

/// 3-vector jet: Taylor coefficients are vectors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VJet<const N: usize> {
    /// Taylor coefficients `f^(k)/k!`; entries at `k >= len` are meaningless.
    pub c: [Vector3<f64>; N],
    /// Number of exact coefficients.
    pub len: usize,
}

/// `k!` as f64 (small k).
pub fn factorial(k: usize) -> f64 {
    let mut f = 1.0;
    for i in 2..k + 1 {
        f *= i as f64;
    }
    f
}

impl<const N: usize> Jet<N> {
    /// A jet whose coefficients are all unknown.
    #[inline]
    pub fn unknown() -> Self {
        Jet {
            c: [0.0; N],
            len: 0,
        }
    }
    /// A constant: exact to every order.
    #[inline]
    pub fn constant(x: f64) -> Self {
        let mut c = [0.0; N];
        c[0] = x;
        Jet { c, len: N }
    }
    /// A known value whose derivatives are not (yet) known.
    #[inline]
    pub fn value_only(x: f64) -> Self {
        let mut j = Self::constant(x);
        j.len = 1;
        j
    }
    /// The independent variable `t` around `t0`: `t0 + (t - t0)`.
    #[inline]
    pub fn variable(t0: f64) -> Self {
        let mut j = Self::constant(t0);
        if N > 1 {
            j.c[1] = 1.0;
        }
        j
    }
    /// Value `f(t)`.
    #[inline]
    pub fn value(&self) -> f64 {
        self.c[0]
    }
    /// The `k`-th time derivative `f^(k)(t)` (NaN if not known exactly).
    #[inline]
    pub fn deriv(&self, k: usize) -> f64 {
        if k < self.len {
            self.c[k] * factorial(k)
        } else {
            f64::NAN
        }
    }
    /// The jet of `ḟ`: one exact coefficient fewer (also for a constant, whose coefficients
    /// are bounded by the capacity `N`).
    #[inline]
    pub fn d(&self) -> Self {
        let mut out = Self::unknown();
        out.len = self.len.saturating_sub(1);
        for k in 0..out.len {
            out.c[k] = (k + 1) as f64 * self.c[k + 1];
        }
        out
    }
    /// Multiply by a plain number (keeps `len`).
    #[inline]
    pub fn scale(&self, s: f64) -> Self {
        let mut out = *self;
        for k in 0..self.len {
            out.c[k] *= s;
        }
        out
    }
    /// `1/f`.
    #[inline]
    pub fn recip(&self) -> Self {
        let mut y = Self::unknown();
        y.len = self.len;
        if self.len == 0 {
            return y;
        }
        y.c[0] = 1.0 / self.c[0];
        for k in 1..self.len {
            let mut s = -0.0; // what `Iterator::sum` starts from, so the result is unchanged
            for j in 1..k + 1 {
                s += self.c[j] * y.c[k - j];
            }
            y.c[k] = -s * y.c[0];
        }
        y
    }
    /// `√f` (needs `f(t) > 0`).
    #[inline]
    pub fn sqrt(&self) -> Self {
        let mut y = Self::unknown();
        y.len = self.len;
        if self.len == 0 {
            return y;
        }
        y.c[0] = self.c[0].sqrt();
        for k in 1..self.len {
            let mut s = -0.0;
            for j in 1..k {
                s += y.c[j] * y.c[k - j];
            }
            y.c[k] = (self.c[k] - s) / (2.0 * y.c[0]);
        }
        y
    }
    /// `(sin f, cos f)`.
    #[inline]
    pub fn sin_cos(&self) -> (Self, Self) {
        let mut s = Self::unknown();
        let mut c = Self::unknown();
        s.len = self.len;
        c.len = self.len;
        if self.len == 0 {
            return (s, c);
        }
        (s.c[0], c.c[0]) = self.c[0].sin_cos();
        for k in 1..self.len {
            let (mut ds, mut dc) = (0.0, 0.0);
            for j in 1..k + 1 {
                let ju = j as f64 * self.c[j];
                ds += ju * c.c[k - j];
                dc -= ju * s.c[k - j];
            }
            s.c[k] = ds / k as f64;
            c.c[k] = dc / k as f64;
        }
        (s, c)
    }
    /// The jet truncated to at most `len` exact coefficients.
    #[inline]
    pub fn truncated(&self, len: usize) -> Self {
        let mut out = *self;
        out.len = self.len.min(len);
        for k in out.len..N {
            out.c[k] = 0.0;
        }
        out
    }
}

impl<const N: usize> Add for Jet<N> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        let mut out = Self::unknown();
        out.len = self.len.min(o.len);
        for k in 0..out.len {
            out.c[k] = self.c[k] + o.c[k];
        }
        out
    }
}

impl<const N: usize> Sub for Jet<N> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        self + (-o)
    }
}

impl<const N: usize> Neg for Jet<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self.scale(-1.0)
    }
}

impl<const N: usize> Mul for Jet<N> {
    type Output = Self;
    /// Cauchy product.
    #[inline]
    fn mul(self, o: Self) -> Self {
        let mut out = Self::unknown();
        out.len = self.len.min(o.len);
        for k in 0..out.len {
            let mut s = -0.0;
            for j in 0..k + 1 {
                s += self.c[j] * o.c[k - j];
            }
            out.c[k] = s;
        }
        out
    }
}

impl<const N: usize> Mul<f64> for Jet<N> {
    type Output = Self;
    #[inline]
    fn mul(self, s: f64) -> Self {
        self.scale(s)
    }
}

impl<const N: usize> VJet<N> {
    /// A vector jet whose coefficients are all unknown.
    #[inline]
    pub fn unknown() -> Self {
        VJet {
            c: [Vector3::zeros(); N],
            len: 0,
        }
    }
    /// A constant vector: exact to every order.
    #[inline]
    pub fn constant(x: Vector3<f64>) -> Self {
        let mut c = [Vector3::zeros(); N];
        c[0] = x;
        VJet { c, len: N }
    }
    /// A known value whose derivatives are not (yet) known.
    #[inline]
    pub fn value_only(x: Vector3<f64>) -> Self {
        let mut j = Self::constant(x);
        j.len = 1;
        j
    }
    /// From time derivatives `[f, ḟ, f̈, ...]` (exact as far as given, up to `N`).
    #[inline]
    pub fn from_derivs(d: &[Vector3<f64>]) -> Self {
        let mut j = Self::unknown();
        j.len = d.len().min(N);
        for k in 0..j.len {
            j.c[k] = d[k] / factorial(k);
        }
        j
    }
    /// From three scalar jets (components).
    #[inline]
    pub fn from_components(x: &Jet<N>, y: &Jet<N>, z: &Jet<N>) -> Self {
        let mut j = Self::unknown();
        j.len = x.len.min(y.len).min(z.len);
        for k in 0..j.len {
            j.c[k] = Vector3::new(x.c[k], y.c[k], z.c[k]);
        }
        j
    }
    /// Value `f(t)`.
    #[inline]
    pub fn value(&self) -> Vector3<f64> {
        self.c[0]
    }
    /// The `k`-th time derivative (NaNs if not known exactly).
    #[inline]
    pub fn deriv(&self, k: usize) -> Vector3<f64> {
        if k < self.len {
            self.c[k] * factorial(k)
        } else {
            Vector3::repeat(f64::NAN)
        }
    }
    /// The jet of `ḟ`: one exact coefficient fewer.
    #[inline]
    pub fn d(&self) -> Self {
        let mut out = Self::unknown();
        out.len = self.len.saturating_sub(1);
        for k in 0..out.len {
            out.c[k] = self.c[k + 1] * (k + 1) as f64;
        }
        out
    }
    /// The state jet `x` with `x(t) = x0` and `ẋ = rate`: one exact coefficient more than
    /// `rate`, at most `cap` (≤ N).
    #[inline]
    pub fn integrate(x0: Vector3<f64>, rate: &Self, cap: usize) -> Self {
        let mut out = Self::unknown();
        out.len = (rate.len + 1).min(cap).min(N);
        out.c[0] = x0;
        for k in 1..out.len {
            out.c[k] = rate.c[k - 1] / k as f64;
        }
        out
    }
    /// Multiply by a plain number (keeps `len`).
    #[inline]
    pub fn scale(&self, s: f64) -> Self {
        VJet {
            c: std::array::from_fn(|k| self.c[k] * s),
            len: self.len,
        }
    }
    /// Add a constant vector.
    #[inline]
    pub fn add_const(&self, v: Vector3<f64>) -> Self {
        let mut out = *self;
        if out.len > 0 {
            out.c[0] += v;
        }
        out
    }
    /// Multiply by a scalar jet.
    #[inline(always)]
    pub fn mul_scalar(&self, s: &Jet<N>) -> Self {
        let mut out = Self::unknown();
        out.len = self.len.min(s.len);
        for k in 0..out.len {
            out.c[k] = self.mul_scalar_coefficient(s, k);
        }
        out
    }
    /// Coefficient `k` of [`VJet::mul_scalar`] (needs coefficients `0..=k` of both).
    #[inline(always)]
    pub fn mul_scalar_coefficient(&self, s: &Jet<N>, k: usize) -> Vector3<f64> {
        let mut acc = Vector3::zeros();
        for j in 0..k + 1 {
            acc += self.c[j] * s.c[k - j];
        }
        acc
    }
    /// Dot product.
    #[inline(always)]
    pub fn dot(&self, o: &Self) -> Jet<N> {
        let mut out = Jet::unknown();
        out.len = self.len.min(o.len);
        for k in 0..out.len {
            out.c[k] = self.dot_coefficient(o, k);
        }
        out
    }
    /// Coefficient `k` of [`VJet::dot`] (needs coefficients `0..=k` of both).
    #[inline(always)]
    pub fn dot_coefficient(&self, o: &Self, k: usize) -> f64 {
        let mut s = -0.0; // what `Iterator::sum` starts from
        for j in 0..k + 1 {
            s += self.c[j].dot(&o.c[k - j]);
        }
        s
    }
    /// Cross product `self × o = S(self) o`.
    #[inline(always)]
    pub fn cross(&self, o: &Self) -> Self {
        let mut out = Self::unknown();
        out.len = self.len.min(o.len);
        for k in 0..out.len {
            let mut acc = Vector3::zeros();
            for j in 0..k + 1 {
                acc += self.c[j].cross(&o.c[k - j]);
            }
            out.c[k] = acc;
        }
        out
    }
    /// `‖f‖²`.
    #[inline]
    pub fn norm_squared(&self) -> Jet<N> {
        self.dot(self)
    }
    /// `‖f‖`.
    #[inline]
    pub fn norm(&self) -> Jet<N> {
        self.norm_squared().sqrt()
    }
    /// `Π(a) f = f - a (aᵀ f)` for a unit vector jet `a`.
    #[inline]
    pub fn project_out_of(&self, a: &Self) -> Self {
        *self - a.mul_scalar(&a.dot(self))
    }
    /// The jet truncated to at most `len` exact coefficients.
    #[inline]
    pub fn truncated(&self, len: usize) -> Self {
        let mut out = *self;
        out.len = self.len.min(len);
        for k in out.len..N {
            out.c[k] = Vector3::zeros();
        }
        out
    }
}

impl<const N: usize> Add for VJet<N> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        VJet {
            c: std::array::from_fn(|k| self.c[k] + o.c[k]),
            len: self.len.min(o.len),
        }
    }
}

impl<const N: usize> Sub for VJet<N> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        VJet {
            c: std::array::from_fn(|k| self.c[k] - o.c[k]),
            len: self.len.min(o.len),
        }
    }
}

impl<const N: usize> Neg for VJet<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self.scale(-1.0)
    }
}

impl<const N: usize> Mul<f64> for VJet<N> {
    type Output = Self;
    #[inline]
    fn mul(self, s: f64) -> Self {
        self.scale(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    type J = Jet<6>;

    /// Jet of `sin(a t² + b t)` at t = t0 against the closed-form derivatives.
    #[test]
    fn sin_of_polynomial_matches_closed_form_derivatives() {
        let (a, b, t0) = (0.7, -0.3, 0.4);
        let t = J::variable(t0);
        let u = t * t * a + t * b;
        let (s, c) = u.sin_cos();
        let u0 = a * t0 * t0 + b * t0;
        let u1 = 2.0 * a * t0 + b;
        let u2 = 2.0 * a;
        // d/dt sin u = u' cos u; d²/dt² = u'' cos u - u'² sin u
        assert_relative_eq!(s.deriv(0), u0.sin(), epsilon = 1e-15);
        assert_relative_eq!(s.deriv(1), u1 * u0.cos(), epsilon = 1e-14);
        assert_relative_eq!(
            s.deriv(2),
            u2 * u0.cos() - u1 * u1 * u0.sin(),
            epsilon = 1e-14
        );
        // third: u''' = 0: -3 u' u'' sin u - u'³ cos u
        assert_relative_eq!(
            s.deriv(3),
            -3.0 * u1 * u2 * u0.sin() - u1.powi(3) * u0.cos(),
            epsilon = 1e-13
        );
        assert_relative_eq!(c.deriv(1), -u1 * u0.sin(), epsilon = 1e-14);
    }

    #[test]
    fn recip_and_sqrt_invert_multiplication() {
        let t = J::variable(0.3);
        let f = t * t + t * 2.0 + J::constant(1.5);
        let one = f * f.recip();
        let back = f.sqrt() * f.sqrt();
        for k in 0..6 {
            assert_relative_eq!(one.c[k], if k == 0 { 1.0 } else { 0.0 }, epsilon = 1e-14);
            assert_relative_eq!(back.c[k], f.c[k], epsilon = 1e-14);
        }
    }

    #[test]
    fn len_tracks_exactness() {
        let a = J::value_only(2.0);
        let b = J::constant(3.0);
        assert_eq!((a * b).len, 1);
        assert_eq!((a * b).d().len, 0);
        // capacity bounds every jet: the derivative of a full jet is full minus one
        assert_eq!(b.d().len, 5);
        let v = VJet::<4>::integrate(Vector3::x(), &VJet::constant(Vector3::y()), 3);
        assert_eq!(v.len, 3);
        assert_relative_eq!(v.deriv(1), Vector3::y());
        assert_relative_eq!(v.deriv(2), Vector3::zeros());
    }

    #[test]
    fn cross_and_dot_obey_product_rule() {
        let t = Jet::<4>::variable(0.0);
        let (s, c) = t.sin_cos();
        let a = VJet::from_components(&s, &c, &Jet::constant(1.0));
        let b = VJet::from_components(&t, &(t * t), &s);
        let x = a.cross(&b);
        let d = a.dot(&b);
        // product rule for the first derivative
        let xd = a.d().cross(&b.truncated(3)) + a.truncated(3).cross(&b.d());
        let dd = a.d().dot(&b.truncated(3)) + a.truncated(3).dot(&b.d());
        assert_relative_eq!(x.deriv(1), xd.deriv(0), epsilon = 1e-14);
        assert_relative_eq!(x.deriv(2), xd.deriv(1), epsilon = 1e-14);
        assert_relative_eq!(d.deriv(2), dd.deriv(1), epsilon = 1e-14);
    }
}
