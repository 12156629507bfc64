//! The `ude-numdiff` baseline's derivatives: low-passed backward differences of `F_xd`, `ω_d`,
//! `r_d`, as [29] computes them (docs/control-law.md §4.5).

use nalgebra::Vector3;

/// Low-passed backward differences of `F_xd`, `ω_d`, `r_d` (the ude-numdiff baseline).
///
/// The three form a cascade: `ω_d` is built from `Ḟ_xd`, and `r_d` from `ω̇_d`. A signal's samples
/// count only from the first sample at which every rate it is built from is known, and its rate
/// starts from its first backward difference (not from zero, which would make the filter ramp up
/// and the next signal in the cascade see that ramp as a fast change: a kick at start-up).
/// Until then its rate is taken as zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NumericalDerivatives {
    /// Time of the previous sample [s].
    pub t: f64,
    /// Previous samples and current filtered rates of `F_xd` [N], `ω_d` [rad/s], `r_d`.
    pub values: [Vector3<f64>; 3],
    pub rates: [Vector3<f64>; 3],
    /// Valid samples seen of each signal, counted up to 2: 0 none, 1 a value, 2 a rate.
    pub seen: [u8; 3],
}

impl NumericalDerivatives {
    /// The filtered rate of signal `i` with the new sample `v` at `t`.
    pub(super) fn rate(
        prev: &Option<Self>,
        next: &mut Self,
        i: usize,
        t: f64,
        v: Vector3<f64>,
        cutoff_hz: f64,
    ) -> Vector3<f64> {
        next.values[i] = v;
        // signals 0..i were updated for this sample already
        let upstream_known = next.seen[..i].iter().all(|&s| s == 2);
        (next.rates[i], next.seen[i]) = match prev {
            _ if !upstream_known => (Vector3::zeros(), 0),
            Some(p) if p.seen[i] == 0 => (Vector3::zeros(), 1),
            Some(p) if t > p.t => {
                let h = t - p.t;
                let difference = (v - p.values[i]) / h;
                let rate = if p.seen[i] == 1 {
                    difference
                } else {
                    let alpha = -(-2.0 * std::f64::consts::PI * cutoff_hz * h).exp_m1();
                    p.rates[i] + (difference - p.rates[i]) * alpha
                };
                (rate, 2)
            }
            Some(p) => (p.rates[i], p.seen[i]),
            None => (Vector3::zeros(), 1),
        };
        next.rates[i]
    }
}
