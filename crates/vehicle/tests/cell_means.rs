//! The mean suspension forces over time cells, from momentum, written here for the tests that
//! drive the hybrid models with the integrator directly (the passage crate computes the loads of
//! a lap the same way; these are the tests' own reference of it).

use nalgebra::{Vector2, Vector4};
use washboard_vehicle::HalfCar;

/// Mean force of a quarter car of mass `m` [kg] over each cell `[t_k, t_{k+1}]` of `bounds`,
/// from its states `(y, ẏ)` at the bounds: `−m Δẏ/Δt` [N] (exact: `m ÿ = −F`).
pub fn quarter(m: f64, bounds: &[f64], states: &[Vector2<f64>]) -> Vec<f64> {
    bounds
        .windows(2)
        .zip(states.windows(2))
        .map(|(t, y)| -m * (y[1][1] - y[0][1]) / (t[1] - t[0]))
        .collect()
}

/// Mean front (`front`) or rear suspension force of a half car over each cell of `bounds`, from
/// its states `(z, ż, θ, θ̇)` at the bounds: `F_f = −(m s_r Δż + J Δθ̇)/(L Δt)`,
/// `F_r = −(m s_f Δż − J Δθ̇)/(L Δt)` [N] (the heave and pitch equations solved for the two
/// forces).
pub fn half(car: &HalfCar, front: bool, bounds: &[f64], states: &[Vector4<f64>]) -> Vec<f64> {
    let (m, j, sf, sr) = (car.mass, car.inertia, car.front.distance, car.rear.distance);
    let l = sf + sr;
    bounds
        .windows(2)
        .zip(states.windows(2))
        .map(|(t, y)| {
            let (dz, dth, dt) = (y[1][1] - y[0][1], y[1][3] - y[0][3], t[1] - t[0]);
            if front {
                -(m * sr * dz + j * dth) / (l * dt)
            } else {
                -(m * sf * dz - j * dth) / (l * dt)
            }
        })
        .collect()
}
