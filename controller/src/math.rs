//! The paper's small vocabulary of maps (Sec. II, Notation).
//!
//! Frame convention everywhere in this crate: the paper's inertial frame {I}, with
//! `e3 = [0, 0, 1]` pointing **down**; gravity is `+g e3`.

use nalgebra::{Matrix3, Vector3};

/// `e3 = [0, 0, 1]`, the inertial "down" axis (and the body z axis in {B}).
pub fn e3() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, 1.0)
}

/// `S(a)`: the skew-symmetric matrix with `S(a) b = a × b`.
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// `Π(a) b = (I - a aᵀ) b`: the projection of `b` onto the plane orthogonal to the unit vector `a`.
pub fn project_out(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    b - a * a.dot(b)
}

/// An angle wrapped into `(-π, π]` [rad].
pub fn wrap_angle(angle: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut a = angle.rem_euclid(two_pi);
    if a > std::f64::consts::PI {
        a -= two_pi;
    }
    a
}

/// Yaw `ψ = atan2(R21, R11)` [rad] of a body-to-inertial rotation matrix (ZYX convention).
pub fn yaw_of(r: &Matrix3<f64>) -> f64 {
    r[(1, 0)].atan2(r[(0, 0)])
}

/// `exp(S(φ))` by Rodrigues' formula: the rotation by the angle `‖φ‖` [rad] about `φ/‖φ‖`.
pub fn exp_so3(phi: &Vector3<f64>) -> Matrix3<f64> {
    let theta2 = phi.norm_squared();
    let k = skew(phi);
    let (a, b) = if theta2 < 1e-12 {
        // Taylor series of sin θ/θ and (1 - cos θ)/θ², exact to double precision here.
        (1.0 - theta2 / 6.0, 0.5 - theta2 / 24.0)
    } else {
        let theta = theta2.sqrt();
        (theta.sin() / theta, (1.0 - theta.cos()) / theta2)
    };
    Matrix3::identity() + k * a + k * k * b
}

/// The nearest rotation matrix to `m` (polar decomposition by Newton iteration), used to remove
/// round-off drift from an integrated attitude.
pub fn orthonormalize(m: &Matrix3<f64>) -> Matrix3<f64> {
    let mut r = *m;
    for _ in 0..3 {
        match r.transpose().try_inverse() {
            Some(inv_t) => r = (r + inv_t) * 0.5,
            None => break,
        }
    }
    r
}

/// `vee`: the vector of a skew-symmetric matrix, `S(a)^∨ = a` (the inverse of [`skew`]); of
/// any matrix, `(m₂₁, m₀₂, m₁₀)`.
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(m[(2, 1)], m[(0, 2)], m[(1, 0)])
}

/// One Newton-Schulz step towards SO(3), `R (3I - RᵀR)/2`: removes the round-off of a product of
/// rotations (quadratic convergence, for an `R` already orthonormal to round-off; far from SO(3)
/// use [`orthonormalize`]).
pub fn renormalize(r: &Matrix3<f64>) -> Matrix3<f64> {
    r * (Matrix3::identity() * 3.0 - r.transpose() * r) * 0.5
}

/// The rotation matrix of an attitude quaternion `[w, x, y, z]` (body to inertial), normalised;
/// an error for a quaternion of (near) zero or non-finite norm. The FMUs' attitude variables use
/// this convention, and hosts that compare against the in-process controller must use this
/// same conversion.
pub fn attitude_from_quaternion(q: [f64; 4]) -> Result<Matrix3<f64>, String> {
    let quat = nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]);
    let norm = quat.norm();
    if !(norm.is_finite() && norm > 1e-9) {
        return Err(format!(
            "quad.attitude {q:?} is not a rotation (norm {norm})"
        ));
    }
    Ok(*nalgebra::UnitQuaternion::from_quaternion(quat)
        .to_rotation_matrix()
        .matrix())
}

/// The quaternion `[w, x, y, z]` of a rotation matrix.
pub fn quaternion_from_attitude(r: &Matrix3<f64>) -> [f64; 4] {
    match unit_quaternion_from_matrix(r) {
        Some(q) => [q.w, q.i, q.j, q.k],
        None => [f64::NAN; 4],
    }
}

/// Most iterations [`unit_quaternion_from_matrix`] takes (a rotation matrix converges in a
/// handful).
const QUATERNION_MAX_ITER: usize = 1000;

/// The unit quaternion of the rotation nearest `r`, `None` if `r` is not finite. nalgebra's
/// `UnitQuaternion::from_matrix` iterates until it converges, which a matrix holding a NaN never
/// does: this one is bounded.
pub fn unit_quaternion_from_matrix(r: &Matrix3<f64>) -> Option<nalgebra::UnitQuaternion<f64>> {
    if !r.iter().all(|x| x.is_finite()) {
        return None;
    }
    Some(nalgebra::UnitQuaternion::from_matrix_eps(
        r,
        f64::EPSILON,
        QUATERNION_MAX_ITER,
        nalgebra::UnitQuaternion::identity(),
    ))
}

/// The quaternion `[w, x, y, z]` of a matrix already in SO(3) (a plant's attitude), in closed
/// form (nalgebra's `from_rotation_matrix`, a few dozen operations against the thousands of
/// [`unit_quaternion_from_matrix`]'s iterations); not finite in, not finite out.
pub fn quaternion_of_rotation(r: &Matrix3<f64>) -> [f64; 4] {
    let rotation = nalgebra::Rotation3::from_matrix_unchecked(*r);
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(&rotation);
    [q.w, q.i, q.j, q.k]
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_closed_form_quaternion_is_the_nearest_rotations_on_so3() {
        for (i, axis) in [
            [0.3, -1.2, 0.7],
            [2.9, 0.1, -0.4],
            [0.0, 0.0, 3.1],
            [1e-9, 0.0, 0.0],
        ]
        .iter()
        .enumerate()
        {
            let r = exp_so3(&Vector3::from(*axis));
            let a = quaternion_of_rotation(&r);
            let b = quaternion_from_attitude(&r);
            let sign = if a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0.0 {
                -1.0
            } else {
                1.0
            };
            for k in 0..4 {
                assert!(
                    (a[k] - sign * b[k]).abs() < 1e-14,
                    "case {i}: {a:?} vs {b:?}"
                );
            }
        }
        let mut bad = Matrix3::identity();
        bad[(0, 1)] = f64::NAN;
        assert!(quaternion_of_rotation(&bad).iter().any(|x| x.is_nan()));
    }

    #[test]
    fn a_quaternion_of_a_non_finite_matrix_is_nan_and_returns() {
        let mut r = Matrix3::identity();
        r[(1, 2)] = f64::NAN;
        assert!(quaternion_from_attitude(&r).iter().all(|x| x.is_nan()));
        // a yaw whose square overflows makes a NaN attitude, which used to hang from_matrix
        let huge = exp_so3(&Vector3::new(0.0, 0.0, -1e308));
        assert!(quaternion_from_attitude(&huge).iter().all(|x| x.is_nan()));
    }

    #[test]
    fn the_bounded_quaternion_matches_the_rotation_it_came_from() {
        for phi in [
            Vector3::new(0.3, -1.2, 2.5),
            Vector3::new(0.0, 0.0, std::f64::consts::PI - 1e-9),
            Vector3::new(1e-9, 0.0, 0.0),
        ] {
            let r = exp_so3(&phi);
            let q = quaternion_from_attitude(&r);
            let back = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                q[0], q[1], q[2], q[3],
            ));
            assert_relative_eq!(*back.to_rotation_matrix().matrix(), r, epsilon = 1e-12);
        }
    }

    #[test]
    fn vee_inverts_skew() {
        let a = Vector3::new(0.3, -1.2, 2.5);
        assert_eq!(vee(&skew(&a)), a);
    }

    #[test]
    fn renormalize_leaves_a_rotation_and_pulls_a_perturbed_one_back() {
        let r = exp_so3(&Vector3::new(0.4, -0.2, 1.1));
        assert!((renormalize(&r) - r).norm() < 1e-15);
        let off = r * 1.0001;
        let back = renormalize(&off);
        assert!((back.transpose() * back - Matrix3::identity()).norm() < 1e-7);
    }

    #[test]
    fn skew_is_the_cross_product() {
        let a = Vector3::new(0.3, -1.2, 2.0);
        let b = Vector3::new(-0.7, 0.4, 0.9);
        assert_relative_eq!(skew(&a) * b, a.cross(&b), epsilon = 1e-15);
    }

    #[test]
    fn projection_is_minus_skew_squared() {
        let a = Vector3::new(0.3, -1.2, 2.0).normalize();
        let b = Vector3::new(-0.7, 0.4, 0.9);
        let s = skew(&a);
        assert_relative_eq!(project_out(&a, &b), -(s * s) * b, epsilon = 1e-14);
    }

    #[test]
    fn wrap_angle_lands_in_half_open_interval() {
        use std::f64::consts::PI;
        assert_relative_eq!(wrap_angle(3.0 * PI), PI, epsilon = 1e-12);
        assert_relative_eq!(wrap_angle(-PI), PI, epsilon = 1e-12);
        assert_relative_eq!(wrap_angle(-0.5), -0.5, epsilon = 1e-15);
        assert_relative_eq!(wrap_angle(7.0), 7.0 - 2.0 * PI, epsilon = 1e-12);
    }

    #[test]
    fn exp_so3_matches_series_and_is_a_rotation() {
        let phi = Vector3::new(0.4, -0.2, 0.9);
        let r = exp_so3(&phi);
        // Series exp(K) = Σ K^k / k!
        let k = skew(&phi);
        let mut series = Matrix3::identity();
        let mut term = Matrix3::identity();
        for i in 1..30 {
            term = term * k / i as f64;
            series += term;
        }
        assert_relative_eq!(r, series, epsilon = 1e-14);
        assert_relative_eq!(r.transpose() * r, Matrix3::identity(), epsilon = 1e-14);
        assert_relative_eq!(
            yaw_of(&exp_so3(&Vector3::new(0.0, 0.0, 0.7))),
            0.7,
            epsilon = 1e-14
        );
    }
}
