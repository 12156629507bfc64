//! Helpers the plant tests share (`rigid_plant.rs`, `plant_crosscheck.rs`).

use controller::Command;
use mujoco_plant::{RigidState, VehicleParams};
use nalgebra::{Matrix3, Vector3};

/// The load at `p_l` moving at `v_l`, the cable taut along `n`, level attitude, the rotors at
/// hover thrust.
pub fn hanging(
    v: &VehicleParams,
    p_l: Vector3<f64>,
    v_l: Vector3<f64>,
    n: Vector3<f64>,
) -> RigidState {
    RigidState::hanging(
        p_l,
        v_l,
        n,
        Vector3::zeros(),
        Matrix3::identity(),
        v.model.ell,
        &Vector3::from(v.airframe.tether_offset),
        v.hover_rotor_thrust(),
    )
}

/// The hover command of `v`: the weight of both bodies, no body rate.
pub fn hover(v: &VehicleParams) -> Command {
    Command {
        thrust: 4.0 * v.hover_rotor_thrust(),
        body_rates: Vector3::zeros(),
    }
}
