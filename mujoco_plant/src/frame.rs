//! The one place where MuJoCo's z-up world meets the paper's z-down frame.
//!
//! MuJoCo world and body frames are the paper's rotated by π about x: `C = diag(1, -1, -1)`
//! (a proper rotation, `C = Cᵀ = C⁻¹`). So `p_paper = C p_mj`, `v_paper = C v_mj`,
//! `R_paper = C R_mj C`, body rates `Ω_paper = C Ω_mj`, forces `f_mj = C f_paper`.
//! MuJoCo quaternions are `[w, x, y, z]`.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// A vector between the frames (the map is its own inverse).
pub fn flip(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.x, -v.y, -v.z)
}

/// A body-to-world rotation between the frames (its own inverse).
pub fn flip_rotation(r: &Matrix3<f64>) -> Matrix3<f64> {
    let c = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
    c * r * c
}

/// MuJoCo quaternion `[w, x, y, z]` to the paper-frame rotation matrix.
pub fn paper_rotation_from_mj_quat(q: &[f64]) -> Matrix3<f64> {
    let r = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
    flip_rotation(r.to_rotation_matrix().matrix())
}

/// Paper-frame rotation matrix to a MuJoCo quaternion `[w, x, y, z]`.
pub fn mj_quat_from_paper_rotation(r: &Matrix3<f64>) -> [f64; 4] {
    controller::math::quaternion_from_attitude(&flip_rotation(r))
}
