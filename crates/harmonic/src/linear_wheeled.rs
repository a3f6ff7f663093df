//! Linear frequency response of the wheeled vehicles: the tyre force, which alone loads the
//! road, per unit road input; the one-passage gain as for the lumped cars ([`crate::linear`]).
//!
//! Two-mass quarter car (`K = c + iΩd`, `K_t = c_t + iΩd_t`, displacements from static
//! equilibrium, forces tension positive): `m_s ÿ_s = −K (y_s − y_u)`,
//! `m_u ÿ_u = K (y_s − y_u) − K_t (y_u − u)`. Eliminating the body, the suspension acts on the
//! wheel as `K (Y_s − Y_u) = H_s Y_u` with `H_s = K m_s Ω² / (K − m_s Ω²)` (the lumped quarter
//! car's response), so `Y_u = K_t U / (K_t − H_s − m_u Ω²)` and the tyre force
//!
//! ```text
//! H_t = F_t / U = K_t (H_s + m_u Ω²) / (K_t − H_s − m_u Ω²)
//! ```
//!
//! ([`LinearWheeledQuarterCar::response`]). For `c_t → ∞`, `m_u → 0` it tends to the lumped
//! `H_s`: the relative change is `O((H_s + m_u Ω²)/c_t)`.
//!
//! Half car with wheels: `q = (z, θ, y_uf, y_ur)`, `(Σ_i g_i g_iᵀ K_i + diag(0, 0, K_tf, K_tr)
//! − Ω² diag(m, J, m_uf, m_ur)) q = (0, 0, K_tf U_f, K_tr U_r)` with `g_f = (1, s_f, −1, 0)`,
//! `g_r = (1, −s_r, 0, −1)` (a 4×4 complex solve per road input), and `F_ti = K_ti (y_ui − U_i)`
//! ([`LinearWheeledHalfCar::response`]); the gain `G = H_ff + H_rr + H_fr e^{−iΩ_w L} +
//! H_rf e^{iΩ_w L}` as for the lumped half car.

use crate::HarmonicError;
use crate::linear::{
    ResponseMatrix, check, check_omega, check_operating, finite_response, linear_element,
    two_axle_gain,
};
use nalgebra::{Matrix4, Vector4};
use num_complex::Complex64;
use washboard_vehicle::{Wheel, WheeledHalfCar, WheeledQuarterCar};

fn wheel(w: &Wheel) -> Result<(f64, f64, f64), HarmonicError> {
    Ok((
        check("wheel mass", w.mass, true)?,
        check("tyre stiffness", w.tyre.stiffness, true)?,
        check("tyre damping", w.tyre.damping, false)?,
    ))
}

/// A validated linear two-mass quarter car (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearWheeledQuarterCar {
    /// Sprung mass m_s [kg].
    pub body_mass: f64,
    /// Suspension stiffness c [N/m].
    pub stiffness: f64,
    /// Suspension damping d [N s/m].
    pub damping: f64,
    /// Unsprung mass m_u [kg].
    pub wheel_mass: f64,
    /// Tyre stiffness c_t [N/m].
    pub tyre_stiffness: f64,
    /// Tyre damping d_t [N s/m].
    pub tyre_damping: f64,
}

impl LinearWheeledQuarterCar {
    /// Validates `car`: linear suspension, masses and tyre stiffness > 0, dampings ≥ 0.
    pub fn new(car: &WheeledQuarterCar) -> Result<Self, HarmonicError> {
        let (stiffness, damping) = linear_element(
            "quarter car",
            &car.body.suspension,
            ("stiffness", "damping"),
        )?;
        let (wheel_mass, tyre_stiffness, tyre_damping) = wheel(&car.wheel)?;
        Ok(Self {
            body_mass: check("mass", car.body.mass, true)?,
            stiffness,
            damping,
            wheel_mass,
            tyre_stiffness,
            tyre_damping,
        })
    }

    /// The tyre-force response `H_t = F_t / u` [N/m] at angular frequency Ω [rad/s] (module
    /// docs); [`HarmonicError::Resonance`] where a denominator vanishes.
    pub fn response(&self, omega: f64) -> Result<Complex64, HarmonicError> {
        check_omega(omega)?;
        let w2 = omega * omega;
        let k = Complex64::new(self.stiffness, omega * self.damping);
        let kt = Complex64::new(self.tyre_stiffness, omega * self.tyre_damping);
        let den_s = k - self.body_mass * w2;
        let hs = if den_s.norm() == 0.0 {
            return Err(HarmonicError::Resonance { omega });
        } else {
            k * self.body_mass * w2 / den_s
        };
        let load = hs + self.wheel_mass * w2;
        let den = kt - load;
        let h = kt * load / den;
        finite_response(h, &[h], omega)
    }

    /// The one-passage gain `G = H_t(v Ω_w)` [N/m].
    pub fn passage_gain(&self, speed: f64, wavenumber: f64) -> Result<Complex64, HarmonicError> {
        check_operating(speed, wavenumber)?;
        self.response(speed * wavenumber)
    }
}

/// A validated linear half car with wheels and tyres (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearWheeledHalfCar {
    car: WheeledHalfCar,
}

impl LinearWheeledHalfCar {
    /// Validates `car`: linear suspensions, masses, inertia, distances and tyre stiffnesses > 0.
    pub fn new(car: &WheeledHalfCar) -> Result<Self, HarmonicError> {
        let b = &car.body;
        linear_element(
            "front",
            &b.front.suspension,
            ("front stiffness", "front damping"),
        )?;
        linear_element(
            "rear",
            &b.rear.suspension,
            ("rear stiffness", "rear damping"),
        )?;
        check("mass", b.mass, true)?;
        check("inertia", b.inertia, true)?;
        check("front distance", b.front.distance, true)?;
        check("rear distance", b.rear.distance, true)?;
        wheel(&car.front_wheel)?;
        wheel(&car.rear_wheel)?;
        Ok(Self { car: *car })
    }

    /// Wheelbase `L = s_f + s_r` [m].
    pub fn wheelbase(&self) -> f64 {
        self.car.body.front.distance + self.car.body.rear.distance
    }

    /// The 2×2 tyre-force response `H_ij = F_ti / u_j` [N/m] at Ω [rad/s] (module docs).
    pub fn response(&self, omega: f64) -> Result<ResponseMatrix, HarmonicError> {
        check_omega(omega)?;
        let b = &self.car.body;
        let w2 = omega * omega;
        let c = |re: f64, im: f64| Complex64::new(re, im);
        let wheels = [&self.car.front_wheel, &self.car.rear_wheel];
        let kt = wheels.map(|w| c(w.tyre.stiffness, omega * w.tyre.damping));
        let mut a = Matrix4::<Complex64>::zeros();
        for (i, (axle, s)) in [(&b.front, b.front.distance), (&b.rear, -b.rear.distance)]
            .into_iter()
            .enumerate()
        {
            let k = c(axle.suspension.stiffness, omega * axle.suspension.damping);
            let mut g = Vector4::<Complex64>::zeros();
            g[0] = c(1.0, 0.0);
            g[1] = c(s, 0.0);
            g[2 + i] = c(-1.0, 0.0);
            a += g * g.transpose() * k;
            a[(2 + i, 2 + i)] += kt[i];
        }
        let masses = [b.mass, b.inertia, wheels[0].mass, wheels[1].mass];
        for (i, m) in masses.iter().enumerate() {
            a[(i, i)] -= c(m * w2, 0.0);
        }
        let lu = a.lu();
        let mut h = ResponseMatrix::zeros();
        for j in 0..2 {
            let mut rhs = Vector4::<Complex64>::zeros();
            rhs[2 + j] = kt[j];
            let q = lu.solve(&rhs).ok_or(HarmonicError::Resonance { omega })?;
            for i in 0..2 {
                let u = if i == j { c(1.0, 0.0) } else { c(0.0, 0.0) };
                h[(i, j)] = kt[i] * (q[2 + i] - u);
            }
        }
        finite_response(h, h.as_slice(), omega)
    }

    /// The one-passage gain `G = H_ff + H_rr + H_fr e^{−iΩ_w L} + H_rf e^{+iΩ_w L}` [N/m].
    pub fn passage_gain(&self, speed: f64, wavenumber: f64) -> Result<Complex64, HarmonicError> {
        check_operating(speed, wavenumber)?;
        let h = self.response(speed * wavenumber)?;
        Ok(two_axle_gain(&h, wavenumber, self.wheelbase()))
    }
}
