//! The law's own velocity observer on the motion-capture positions (docs/control-law.md §13):
//! the motion-capture loop's velocity filter with the law's estimate of the accelerations
//! driving it, so that what the bodies are known to do shows without the filter's lag.

use nalgebra::Vector3;

/// A velocity observer per body: the first-order filter of a motion-capture loop, predicted
/// with the accelerations the law estimates.
///
/// A motion-capture loop differences positions over one sample `h` and low-passes the result,
/// `v̂_k = v̂_{k-1} + α(z_k - v̂_{k-1})`, `z_k = (p_k - p_{k-1})/h`, `α = 1 - e^{-2π f_c h}`: its
/// `v̂` trails the velocity by `h/2 + (1 - α)h/α` (11.4 ms at 100 Hz and 15 Hz), and the law's
/// backstepping feeds that lag back. The observer runs a filter of the same form, of its own
/// cut-off `f_o` (`β = 1 - e^{-2π f_o h}`), with the acceleration `a` the law expects over the
/// sample:
///
/// `ṽ_k = ṽ_{k-1} + h a_{k-1} + β (z_k - ṽ_{k-1} - h a_{k-1}/2)`
///
/// (the prediction `ṽ + h a`, corrected by the measured mean velocity over the sample against
/// the predicted one, `ṽ + h a/2`). With `β = α`, where `a` is the true acceleration (held over the sample),
/// `ṽ` is the velocity with no lag and the filter's noise rejection: the same as the measured
/// `v̂` plus what its filter still owes, `c_k = v_k - v̂_k = (1 - α)c_{k-1} + h(1 - α/2)a_{k-1}`
/// (`ṽ_k = v̂_k + c_k` exactly, by induction). Where `a` is wrong (a gust not yet estimated),
/// the correction takes the error out at the rate `β`. Since the lag a smaller `β` adds is
/// only the unpredicted acceleration's, `f_o` may be below the filter's (the default, 10 Hz
/// against 15). A
/// jump no model predicts (a strike: 1 m/s in a sample) shows as an innovation
/// `i = z - ṽ - h a/2` far above the noise; where the distance it stands for over the sample,
/// `|i| h`, is beyond a threshold `θ` [m] the gain rises to take it in:
/// `β + (1 - β) clamp((|i| h - θ)/θ, 0, 1)`, the whole innovation beyond `2θ` (`θ = 0`: `β`
/// always). In distance, the threshold stands against the positions' noise whatever
/// the sample rate.
///
/// The accelerations are the law's estimates after its update at `t_{k-1}` (world frame):
/// with the disturbance-aware model (§4.3), the load's `a_L = T_x n/m_L + g e3 + a_L,att + c_L`
/// (its filter's model plus its constant: the load's acceleration with the disturbance the
/// model has learnt) and the cable's `ẏ_C = a_Y + c_C`; with the other models, the UDEs'
/// `a_L = F_xd/m_L + g e3 + Δ̂_L` (16), (14) and `ẏ_C = a_C + Δ̂_C`. The quadrotor's follows
/// from `p_Q = p_L + ℓ n`: `a_Q = a_L + ℓ n̈`, `n̈ = -ẏ_C` (`y_C = S(n)ω = -ṅ`).
/// Units: m, m/s, m/s².
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityObserver {
    /// Time of the last update [s].
    pub t: f64,
    /// The load's and the quadrotor's measured positions at `t` [m].
    pub p_l: Vector3<f64>,
    pub p_q: Vector3<f64>,
    /// The observed velocities at `t` [m/s].
    pub v_l: Vector3<f64>,
    pub v_q: Vector3<f64>,
    /// The accelerations held since `t` [m/s²].
    pub a_l: Vector3<f64>,
    pub a_q: Vector3<f64>,
    /// The mean square of each body's innovation distance `|i| h` over the samples not taken
    /// as a whole jump [m²] (load, quadrotor; exponential, [`NOISE_TIME_CONSTANT_S`]): the noise
    /// the jump threshold must stand above.
    pub noise_l: f64,
    pub noise_q: f64,
}

/// The jump threshold in use is at least this many root-mean-square innovation distances
/// (`θ' = max(θ, κ √noise)`): with the paper's 0.3 mm motion capture `κ √noise` ≈ 2.2 mm, under
/// the declared `θ` = 3 mm; with a noisier one the threshold rises with the noise, so that noise
/// is never taken for a jump (docs/control-law.md §13). Beyond `κ` = 3 rms, the norm of a 3-D
/// Gaussian innovation lies with a probability of about 6e-6 a sample.
pub const JUMP_NOISE_FACTOR: f64 = 3.0;
/// Time constant of the innovation's mean square [s].
pub const NOISE_TIME_CONSTANT_S: f64 = 1.0;

impl VelocityObserver {
    /// Numbers in [`VelocityObserver::to_vector`]: `p_L`, `p_Q`, `ṽ_L`, `ṽ_Q`, `a_L`, `a_Q`.
    pub const LEN: usize = 20;

    /// Started on a measurement (its positions and velocities), no acceleration held, the
    /// innovation's mean square at `θ²` (`jump` [m]): until it has seen the noise, the threshold
    /// in use is `κ θ` and falls to the noise's over a few [`NOISE_TIME_CONSTANT_S`] (to `θ` in
    /// 2.9 s with the paper's 0.3 mm motion capture), so that no noise is taken for a jump
    /// before the observer knows it.
    pub fn start(
        t: f64,
        (p_l, p_q): (Vector3<f64>, Vector3<f64>),
        (v_l, v_q): (Vector3<f64>, Vector3<f64>),
        jump: f64,
    ) -> Self {
        let noise = jump * jump;
        let zero = Vector3::zeros();
        VelocityObserver {
            t,
            p_l,
            p_q,
            v_l,
            v_q,
            a_l: zero,
            a_q: zero,
            noise_l: noise,
            noise_q: noise,
        }
    }

    /// The observer at `t` given the positions measured then, for its cut-off `cutoff_hz` [Hz]
    /// (`f_o`) and a jump threshold `jump` [m] (unchanged where `t` is not later than the last
    /// update).
    pub fn advance(
        &self,
        t: f64,
        positions: (Vector3<f64>, Vector3<f64>),
        cutoff_hz: f64,
        jump: f64,
    ) -> Self {
        self.advance_with_jumps(t, positions, cutoff_hz, jump).0
    }

    /// [`VelocityObserver::advance`], and for each body (load, quadrotor) the jump it took
    /// whole, `(1 - β) i` [m/s], where the innovation is beyond twice the threshold (`|i| h ≥
    /// 2θ`, taken whole; zero otherwise, where the observer only blends it in): a strike, which
    /// the law keeps out of its UDEs (docs/control-law.md §13).
    pub fn advance_with_jumps(
        &self,
        t: f64,
        (p_l, p_q): (Vector3<f64>, Vector3<f64>),
        cutoff_hz: f64,
        jump: f64,
    ) -> (Self, [Vector3<f64>; 2]) {
        let h = t - self.t;
        if !(h > 0.0) {
            return (*self, [Vector3::zeros(); 2]);
        }
        let beta0 = -(-2.0 * std::f64::consts::PI * cutoff_hz * h).exp_m1();
        let weight = -(-h / NOISE_TIME_CONSTANT_S).exp_m1();
        let step = |v: &Vector3<f64>,
                    a: &Vector3<f64>,
                    p0: &Vector3<f64>,
                    p1: &Vector3<f64>,
                    noise: f64| {
            let innovation = (p1 - p0) / h - v - a * (h / 2.0);
            let distance = innovation.norm() * h;
            let threshold = jump.max(JUMP_NOISE_FACTOR * noise.max(0.0).sqrt());
            let w = if jump > 0.0 {
                ((distance - threshold) / threshold).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let extra = innovation * ((1.0 - beta0) * w);
            let filtered = v + a * h + innovation * beta0;
            // a jump taken whole (beyond 2θ') is surely no noise nor model error: reported, and
            // kept out of the noise's mean square
            let (taken_whole, noise) = if w >= 1.0 {
                (extra, noise)
            } else {
                (
                    Vector3::zeros(),
                    noise + weight * (distance * distance - noise),
                )
            };
            (filtered + extra, taken_whole, noise)
        };
        let (v_l, jump_l, noise_l) = step(&self.v_l, &self.a_l, &self.p_l, &p_l, self.noise_l);
        let (v_q, jump_q, noise_q) = step(&self.v_q, &self.a_q, &self.p_q, &p_q, self.noise_q);
        let next = VelocityObserver {
            t,
            p_l,
            p_q,
            v_l,
            v_q,
            noise_l,
            noise_q,
            ..*self
        };
        (next, [jump_l, jump_q])
    }

    /// Hold the accelerations the law estimates now, each where it is finite (else zero).
    pub fn hold(&mut self, a_l: Vector3<f64>, a_q: Vector3<f64>) {
        let finite = |v: Vector3<f64>| {
            if v.iter().all(|x| x.is_finite()) {
                v
            } else {
                Vector3::zeros()
            }
        };
        (self.a_l, self.a_q) = (finite(a_l), finite(a_q));
    }

    /// `p_L`, `p_Q`, `ṽ_L`, `ṽ_Q`, `a_L`, `a_Q`.
    pub fn to_vector(&self) -> [f64; Self::LEN] {
        let mut x = [0.0; Self::LEN];
        let vs = [self.p_l, self.p_q, self.v_l, self.v_q, self.a_l, self.a_q];
        for (i, v) in vs.iter().enumerate() {
            x[3 * i..3 * i + 3].copy_from_slice(v.as_slice());
        }
        (x[18], x[19]) = (self.noise_l, self.noise_q);
        x
    }

    /// From [`VelocityObserver::to_vector`]'s numbers, as last updated at `t`.
    pub fn from_vector(t: f64, x: &[f64]) -> Self {
        let v = |i: usize| Vector3::new(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
        VelocityObserver {
            t,
            p_l: v(0),
            p_q: v(1),
            v_l: v(2),
            v_q: v(3),
            a_l: v(4),
            a_q: v(5),
            noise_l: x[18],
            noise_q: x[19],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The motion-capture loop of `src/sensing.rs` without noise: backward difference, then the
    /// first-order low-pass.
    fn filtered(
        v_prev: Vector3<f64>,
        p0: Vector3<f64>,
        p1: Vector3<f64>,
        h: f64,
        f: f64,
    ) -> Vector3<f64> {
        let alpha = 1.0 - (-2.0 * std::f64::consts::PI * f * h).exp();
        v_prev + ((p1 - p0) / h - v_prev) * alpha
    }

    /// The observer at rest at the origin with a noiseless history (its threshold in use is the
    /// declared `θ`, `jump`).
    fn quiet_at_rest(jump: f64) -> VelocityObserver {
        let zero = Vector3::zeros();
        VelocityObserver {
            noise_l: 0.0,
            noise_q: 0.0,
            ..VelocityObserver::start(0.0, (zero, zero), (zero, zero), jump)
        }
    }

    /// A strike's jump (1 m/s over a 10 ms sample: 10 mm) after 5 s at rest under position
    /// noise of `sigma` [m] per axis (a fixed pseudo-random sequence): the jump reported, and
    /// whether any noise sample was reported as a jump.
    fn strike_after_noise(sigma: f64) -> (Vector3<f64>, bool) {
        let (h, f, jump) = (0.01, 15.0, 0.003);
        let mut seed: u64 = 7;
        let mut gauss = || {
            // Box-Muller on a 64-bit LCG
            let mut u = || {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((seed >> 11) as f64 + 0.5) / (1u64 << 53) as f64
            };
            let (a, b) = (u(), u());
            (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
        };
        let mut noisy = |p: Vector3<f64>| p + Vector3::new(gauss(), gauss(), gauss()) * sigma;
        let zero = Vector3::zeros();
        let mut obs = VelocityObserver::start(0.0, (noisy(zero), zero), (zero, zero), jump);
        let mut false_jump = false;
        for k in 1..=500 {
            let (next, [jl, _]) =
                obs.advance_with_jumps(k as f64 * h, (noisy(zero), zero), f, jump);
            false_jump |= jl != zero;
            obs = next;
        }
        let struck = noisy(Vector3::new(0.01, 0.0, 0.0));
        let (_, [jl, _]) = obs.advance_with_jumps(501.0 * h, (struck, zero), f, jump);
        (jl, false_jump)
    }

    #[test]
    fn the_jump_threshold_rises_with_the_noise_so_that_noise_is_never_a_jump() {
        // the paper's 0.3 mm: no noise taken for a jump, the strike taken whole
        let (jl, false_jump) = strike_after_noise(0.0003);
        assert!(!false_jump);
        assert!(jl.x > 0.3, "{jl}");
        // at 1 and 2 mm the same fixed 3 mm threshold would take the noise for jumps (the
        // innovation distance is √6 σ in norm): the threshold in use rises with it, and a strike
        // ten times the noise's threshold no longer stands out whole
        for sigma in [0.001, 0.002] {
            let (_, false_jump) = strike_after_noise(sigma);
            assert!(!false_jump, "{sigma}: noise taken for a jump");
        }
        let (jl, _) = strike_after_noise(0.002);
        assert_eq!(
            jl,
            Vector3::zeros(),
            "at 2 mm of noise a 10 mm jump is within it"
        );
    }

    #[test]
    fn observer_told_the_accelerations_has_no_lag() {
        // accelerations held over each sample: the observer told them recovers the true
        // velocity to rounding, while the filter alone lags it
        let (h, f) = (0.01, 15.0);
        let accel = |k: usize| {
            let k = k as f64;
            Vector3::new((k * 0.07).sin() * 3.0, 1.0, -(k * 0.13).cos())
        };
        let (mut p, mut v) = (Vector3::new(0.1, -0.2, -1.0), Vector3::new(0.3, 0.0, 0.1));
        let mut v_hat = v;
        let mut obs = VelocityObserver::start(0.0, (p, p), (v, v), 0.0);
        let mut worst_filter: f64 = 0.0;
        for k in 0..300 {
            let a = accel(k);
            obs.hold(a, a);
            let p1 = p + v * h + a * (h * h / 2.0);
            let v1 = v + a * h;
            v_hat = filtered(v_hat, p, p1, h, f);
            obs = obs.advance((k + 1) as f64 * h, (p1, p1), f, 0.0);
            (p, v) = (p1, v1);
            assert!(
                (obs.v_l - v).norm() < 1e-10,
                "sample {k}: {} against {}",
                obs.v_l,
                v
            );
            worst_filter = worst_filter.max((v_hat - v).norm());
        }
        // the filter's lag: about 11 ms times |a| of about 3 m/s²
        assert!(
            worst_filter > 0.02,
            "the filter alone lags by {worst_filter} m/s"
        );
    }

    #[test]
    fn observer_told_no_acceleration_is_the_motion_capture_filter() {
        let (h, f) = (0.01, 15.0);
        let mut p = Vector3::zeros();
        let v0 = Vector3::new(0.5, 0.0, 0.0);
        let (mut v_hat, mut obs) = (v0, VelocityObserver::start(0.0, (p, p), (v0, v0), 0.0));
        for k in 0..100 {
            let k1 = (k + 1) as f64;
            let p1 = Vector3::new((k1 * 0.1).sin(), (k1 * 0.05).cos(), 0.01 * k1);
            v_hat = filtered(v_hat, p, p1, h, f);
            obs = obs.advance(k1 * h, (p1, p1), f, 0.0);
            p = p1;
            assert!((obs.v_l - v_hat).norm() < 1e-12 && (obs.v_q - v_hat).norm() < 1e-12);
        }
    }

    #[test]
    fn a_jump_beyond_twice_the_threshold_is_taken_whole_and_noise_below_it_is_filtered() {
        let (h, f, jump) = (0.01, 15.0, 0.003);
        let alpha = 1.0 - (-2.0 * std::f64::consts::PI * f * h).exp();
        let obs = quiet_at_rest(jump);
        // the load moves 1 m/s in x over the sample (a strike), the quadrotor 0.1 m/s
        let (pl, pq) = (Vector3::new(0.01, 0.0, 0.0), Vector3::new(0.001, 0.0, 0.0));
        let next = obs.advance(h, (pl, pq), f, jump);
        assert!(
            (next.v_l - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-12,
            "{}",
            next.v_l
        );
        assert!(
            (next.v_q - Vector3::new(0.1 * alpha, 0.0, 0.0)).norm() < 1e-12,
            "{}",
            next.v_q
        );
        // between θ and 2θ: the gain in between
        let half = obs.advance(h, (Vector3::new(0.0045, 0.0, 0.0), pq), f, jump);
        let w = (0.45 * h - jump) / jump;
        let beta = alpha + (1.0 - alpha) * w;
        assert!((half.v_l.x - 0.45 * beta).abs() < 1e-12, "{}", half.v_l.x);
        // no threshold: the filter's rate whatever the innovation
        let plain = obs.advance(h, (pl, pq), f, 0.0);
        assert!((plain.v_l.x - alpha).abs() < 1e-12);
    }

    #[test]
    fn the_jump_reported_is_what_the_jump_gain_added_over_the_filters_own() {
        let (h, f, jump) = (0.01, 15.0, 0.003);
        let obs = quiet_at_rest(jump);
        let (pl, pq) = (
            Vector3::new(0.01, -0.004, 0.0),
            Vector3::new(0.001, 0.0, 0.0),
        );
        let (next, [jl, jq]) = obs.advance_with_jumps(h, (pl, pq), f, jump);
        let plain = obs.advance(h, (pl, pq), f, 0.0);
        assert!((next.v_l - plain.v_l - jl).norm() < 1e-15, "{jl}");
        // beyond 2θ the whole innovation is taken: the jump is what the filter's α leaves
        let alpha = 1.0 - (-2.0 * std::f64::consts::PI * f * h).exp();
        let expected = Vector3::new(1.0, -0.4, 0.0) * (1.0 - alpha);
        assert!((jl - expected).norm() < 1e-12, "{jl}");
        // the quadrotor's 0.1 m/s over the sample is 1 mm, under θ: no jump
        assert_eq!(jq, Vector3::zeros());
        assert_eq!(next.v_q, plain.v_q);
        // between θ and 2θ the observer blends the innovation in, and reports no jump
        let half = Vector3::new(0.0045, 0.0, 0.0);
        let (blended, [jl, _]) = obs.advance_with_jumps(h, (half, pq), f, jump);
        assert!(blended.v_l.x > obs.advance(h, (half, pq), f, 0.0).v_l.x);
        assert_eq!(jl, Vector3::zeros());
    }
}
