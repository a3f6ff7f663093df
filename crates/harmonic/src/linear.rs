//! Linear frequency response of the half car and quarter car; one-passage amplification V and
//! phase shift Δε (the paper's §2).
//!
//! ## Model and conventions
//!
//! Half car (heave `z`, pitch `θ`, pitch inertia `J` about the centre of gravity):
//!
//! ```text
//! m z̈ = −F_f − F_r,      J θ̈ = −s_f F_f + s_r F_r,
//! F_i = c_i (y_i − u_i) + d_i (ẏ_i − u̇_i),   y_f = z + s_f θ,   y_r = z − s_r θ,
//! ```
//!
//! front wheel at `X + s_f`, rear wheel at `X − s_r`, `X = v t`, `F` [N] positive in tension
//! (the repository's docs/conventions.md). For a harmonic input `u_j(t) = Re(U_j e^{iΩt})` the steady forces are
//! `F_i = Re(Σ_j H_ij U_j e^{iΩt})`: [`LinearHalfCar::response`] returns the 2×2 complex matrix
//! `H_ij = F_i / u_j` [N/m], i, j ∈ {front, rear} (index 0 = front, 1 = rear).
//!
//! It is computed without cancellation at low frequency and without dividing by `J`: with
//! `q = (z, θ)`, `T = [[1, s_f], [1, −s_r]]` (so `y = T q`), `K = diag(c_i + iΩd_i)`,
//! `M = diag(m, J)`, the equations read `(TᵀKT − Ω²M) q = TᵀK U` and `TᵀF = Ω² M q`, so
//! `H = Ω² T⁻ᵀ M (TᵀKT − Ω²M)⁻¹ TᵀK` (a closed-form 2×2 solve; `T⁻ᵀ` needs only the wheelbase
//! `L = s_f + s_r > 0`). `J = 0` (μ = 0) is therefore regular. `H` is symmetric (reciprocity,
//! `H_fr = H_rf`); undamped it is real.
//!
//! ## One passage
//!
//! A road `u(x) = Re(A e^{iΩ_w x})` is seen by the front wheel as `U_f = A e^{iΩ_w s_f}` and by the
//! rear wheel as `U_r = A e^{−iΩ_w s_r}` at `Ω = v Ω_w`. The road point `x` is loaded by the front
//! force when the front wheel is at `x` (`t = (x − s_f)/v`) plus the rear force when the rear wheel
//! is at `x` (`t = (x + s_r)/v`). Collecting the `e^{iΩ_w x}` coefficient,
//!
//! ```text
//! Δu = p·N  ⇒  A' = A (1 + p G),   G = H_ff + H_rr + H_fr e^{−iΩ_w L} + H_rf e^{+iΩ_w L}
//! ```
//!
//! ([`LinearHalfCar::passage_gain`], [N/m]). With `V = |1 + pG|`, `Δε = arg(1 + pG)`, a road
//! `û cos(Ω_w x + φ)` becomes `V û cos(Ω_w x + φ + Δε)` ([`amplification`]). Undamped, `G` is real
//! (reciprocity makes the two cross terms `2 H_fr cos(Ω_w L)`), so `Δε = 0`, or `Δε = π` where one
//! passage overshoots (`1 + pG < 0`) and the pattern flips.
//!
//! Quarter car (`m ÿ = −F`): `G = H = mΩ² (c + iΩd) / (c − mΩ² + iΩd)`
//! ([`LinearQuarterCar::response`]).
//!
//! Sign check: far above resonance `G → −(c + iΩd)`: at a crest the spring is compressed
//! (`F < 0`, the wheel presses harder) and `Δu = p·F < 0` lowers it.
//!
//! Short waves: for wavenumber `k` the per-pass factor with a contact patch is
//! `|1 + p G(k) f(k)²|` ([`growth_factor`]), `f(k) = sinc(k a / 2)` ([`contact_patch_factor`]; with
//! point contact the load window is the sample's cell instead: the plan's `pass_theory`): the
//! patch filters both what the wheel sees and where its force goes.
//!
//! ## References
//! - H. Vogt, H. Hetzler, W. Seemann, PAMM 11, 343–344 (2011), §2.

use crate::HarmonicError;
use nalgebra::Matrix2;
use num_complex::Complex64;
use washboard_vehicle::{HalfCar, QuarterCar, Suspension};

/// The 2×2 complex frequency response `H_ij = F_i / u_j` [N/m]; index 0 = front, 1 = rear.
pub type ResponseMatrix = Matrix2<Complex64>;

pub(crate) fn check(name: &'static str, value: f64, positive: bool) -> Result<f64, HarmonicError> {
    let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
    if ok {
        Ok(value)
    } else {
        Err(HarmonicError::InvalidParameter {
            name,
            value,
            reason: if positive {
                "must be finite and > 0"
            } else {
                "must be finite and >= 0"
            },
        })
    }
}

pub(crate) fn linear_element(
    axle: &'static str,
    s: &Suspension,
    names: (&'static str, &'static str),
) -> Result<(f64, f64), HarmonicError> {
    if !s.is_linear() {
        return Err(HarmonicError::NonlinearSuspension {
            axle,
            bilinear: s.bilinear,
            friction: s.friction,
            cubic_stiffness: s.cubic_stiffness,
        });
    }
    Ok((
        check(names.0, s.stiffness, false)?,
        check(names.1, s.damping, false)?,
    ))
}

/// Checks that the angular frequency `omega` [rad/s] of a response is finite.
pub(crate) fn check_omega(omega: f64) -> Result<(), HarmonicError> {
    if omega.is_finite() {
        Ok(())
    } else {
        Err(HarmonicError::InvalidParameter {
            name: "omega",
            value: omega,
            reason: "must be finite",
        })
    }
}

/// `h` (a response [N/m] at `omega` [rad/s] whose entries are `entries`) where every entry is
/// finite; [`HarmonicError::Resonance`] otherwise (an undamped system driven at a natural
/// frequency).
pub(crate) fn finite_response<T>(
    h: T,
    entries: &[Complex64],
    omega: f64,
) -> Result<T, HarmonicError> {
    if entries.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
        Ok(h)
    } else {
        Err(HarmonicError::Resonance { omega })
    }
}

/// The one-passage gain of a two-axle car from its 2×2 response `h` [N/m] (front first) on a
/// road of wavenumber Ω_w [rad/m] with the axles `wheelbase` L [m] apart:
/// `G = H_ff + H_rr + H_fr e^{−iΩ_w L} + H_rf e^{+iΩ_w L}` [N/m].
pub(crate) fn two_axle_gain(h: &ResponseMatrix, wavenumber: f64, wheelbase: f64) -> Complex64 {
    let (s, c) = (wavenumber * wheelbase).sin_cos();
    let back = Complex64::new(c, -s); // e^{−iΩ_w L}
    h[(0, 0)] + h[(1, 1)] + h[(0, 1)] * back + h[(1, 0)] * back.conj()
}

/// Checks speed v [m/s] (≥ 0, the vehicle drives towards +x) and wavenumber k [rad/m] (≥ 0).
pub(crate) fn check_operating(speed: f64, wavenumber: f64) -> Result<(), HarmonicError> {
    check("speed", speed, false)?;
    check("wavenumber", wavenumber, false)?;
    Ok(())
}

/// A validated linear pitch-plane half car: the parameters of [`HalfCar`] with linear suspensions
/// only (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearHalfCar {
    /// Body mass m [kg].
    pub mass: f64,
    /// Pitch inertia J [kg m²] (0 allowed).
    pub inertia: f64,
    /// Front distance s_f [m] from the centre of gravity.
    pub s_f: f64,
    /// Rear distance s_r [m] from the centre of gravity.
    pub s_r: f64,
    /// Front stiffness c_f [N/m].
    pub c_f: f64,
    /// Front damping d_f [N s/m].
    pub d_f: f64,
    /// Rear stiffness c_r [N/m].
    pub c_r: f64,
    /// Rear damping d_r [N s/m].
    pub d_r: f64,
}

impl LinearHalfCar {
    /// Validates `car`: linear suspensions (else [`HarmonicError::NonlinearSuspension`]),
    /// `m > 0`, `J ≥ 0`, `s_f, s_r ≥ 0` with `s_f + s_r > 0`, `c, d ≥ 0`, all finite.
    pub fn new(car: &HalfCar) -> Result<Self, HarmonicError> {
        let (c_f, d_f) = linear_element(
            "front",
            &car.front.suspension,
            ("front.stiffness", "front.damping"),
        )?;
        let (c_r, d_r) = linear_element(
            "rear",
            &car.rear.suspension,
            ("rear.stiffness", "rear.damping"),
        )?;
        let s_f = check("front.distance", car.front.distance, false)?;
        let s_r = check("rear.distance", car.rear.distance, false)?;
        check("wheelbase", s_f + s_r, true)?;
        Ok(Self {
            mass: check("mass", car.mass, true)?,
            inertia: check("inertia", car.inertia, false)?,
            s_f,
            s_r,
            c_f,
            d_f,
            c_r,
            d_r,
        })
    }

    /// Wheelbase `L = s_f + s_r` [m].
    pub fn wheelbase(&self) -> f64 {
        self.s_f + self.s_r
    }

    /// The frequency response `H_ij = F_i / u_j` [N/m] at angular frequency `omega` Ω [rad/s]
    /// (closed-form 2×2 solve, no allocation). Errors: `omega` not finite;
    /// [`HarmonicError::Resonance`] where the undamped system is driven exactly at a natural
    /// frequency.
    pub fn response(&self, omega: f64) -> Result<ResponseMatrix, HarmonicError> {
        check_omega(omega)?;
        let w2 = omega * omega;
        let (sf, sr) = (self.s_f, self.s_r);
        let kf = Complex64::new(self.c_f, omega * self.d_f);
        let kr = Complex64::new(self.c_r, omega * self.d_r);
        // A = TᵀKT − Ω²M (symmetric).
        let a11 = kf + kr - self.mass * w2;
        let a12 = kf * sf - kr * sr;
        let a22 = kf * (sf * sf) + kr * (sr * sr) - self.inertia * w2;
        let det = a11 * a22 - a12 * a12;
        if det.re == 0.0 && det.im == 0.0 {
            return Err(HarmonicError::Resonance { omega });
        }
        let inv_det = det.inv();
        // B = TᵀK: columns are the generalized forces of a unit road input at each wheel.
        let (b11, b12, b21, b22) = (kf, kr, kf * sf, -kr * sr);
        // Q = A⁻¹ B via the adjugate; rows scaled by M give Mq per unit input.
        let q11 = (a22 * b11 - a12 * b21) * inv_det;
        let q12 = (a22 * b12 - a12 * b22) * inv_det;
        let q21 = (a11 * b21 - a12 * b11) * inv_det;
        let q22 = (a11 * b22 - a12 * b12) * inv_det;
        // M q per unit road input (rows: heave, pitch; columns: front, rear input).
        let (r11, r12) = (q11 * self.mass, q12 * self.mass);
        let r22 = q22 * self.inertia;
        // F = Ω² T⁻ᵀ M q, T⁻ᵀ = (1/L) [[s_r, 1], [s_f, −1]]. The response is symmetric
        // (reciprocity: A is symmetric); its off-diagonal entry is computed once and used for
        // both, so an undamped G is exactly real (the unit tests check the symmetry against an
        // unsymmetrised direct solve).
        let scale = w2 / (sf + sr);
        let h_ff = (r11 * sr + q21 * self.inertia) * scale;
        let h_fr = (r12 * sr + r22) * scale;
        let h_rr = (r12 * sf - r22) * scale;
        let h = ResponseMatrix::new(h_ff, h_fr, h_fr, h_rr);
        finite_response(h, h.as_slice(), omega)
    }

    /// The one-passage gain `G = H_ff + H_rr + H_fr e^{−iΩ_w L} + H_rf e^{+iΩ_w L}` [N/m] for a road
    /// of wavenumber `wavenumber` Ω_w [rad/m] at `speed` v [m/s] (Ω = v Ω_w): the road phasor
    /// becomes `A (1 + p G)` under `Δu = p·N`.
    pub fn passage_gain(&self, speed: f64, wavenumber: f64) -> Result<Complex64, HarmonicError> {
        check_operating(speed, wavenumber)?;
        let h = self.response(speed * wavenumber)?;
        Ok(two_axle_gain(&h, wavenumber, self.wheelbase()))
    }
}

/// A validated linear quarter car: `m ÿ = −F`, `F = c (y − u) + d (ẏ − u̇)` (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearQuarterCar {
    /// Mass m [kg].
    pub mass: f64,
    /// Stiffness c [N/m].
    pub stiffness: f64,
    /// Damping d [N s/m].
    pub damping: f64,
}

impl LinearQuarterCar {
    /// Validates `car`: linear suspension, `m > 0`, `c, d ≥ 0`, finite.
    pub fn new(car: &QuarterCar) -> Result<Self, HarmonicError> {
        let (stiffness, damping) =
            linear_element("quarter car", &car.suspension, ("stiffness", "damping"))?;
        Ok(Self {
            mass: check("mass", car.mass, true)?,
            stiffness,
            damping,
        })
    }

    /// The frequency response `H = F / u = mΩ² (c + iΩd) / (c − mΩ² + iΩd)` [N/m] at angular
    /// frequency `omega` Ω [rad/s]; [`HarmonicError::Resonance`] at an undamped resonance.
    pub fn response(&self, omega: f64) -> Result<Complex64, HarmonicError> {
        check_omega(omega)?;
        let mw2 = self.mass * omega * omega;
        let k = Complex64::new(self.stiffness, omega * self.damping);
        let den = k - mw2;
        if den.re == 0.0 && den.im == 0.0 {
            return Err(HarmonicError::Resonance { omega });
        }
        let h = k * mw2 / den;
        finite_response(h, &[h], omega)
    }

    /// The one-passage gain `G = H(v Ω_w)` [N/m] (one wheel: the road point is loaded once).
    pub fn passage_gain(&self, speed: f64, wavenumber: f64) -> Result<Complex64, HarmonicError> {
        check_operating(speed, wavenumber)?;
        self.response(speed * wavenumber)
    }
}

/// A validated linear vehicle of either kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LinearVehicle {
    /// The 1-DoF quarter car.
    Quarter(LinearQuarterCar),
    /// The 2-DoF pitch-plane half car.
    Half(LinearHalfCar),
    /// The two-mass quarter car (body, wheel, tyre): the tyre force loads the road.
    WheeledQuarter(crate::linear_wheeled::LinearWheeledQuarterCar),
    /// The half car with a wheel and tyre per axle (4 DoF).
    WheeledHalf(crate::linear_wheeled::LinearWheeledHalfCar),
}

impl LinearVehicle {
    /// Validates a quarter car (see [`LinearQuarterCar::new`]).
    pub fn quarter(car: &QuarterCar) -> Result<Self, HarmonicError> {
        LinearQuarterCar::new(car).map(Self::Quarter)
    }

    /// Validates a half car (see [`LinearHalfCar::new`]).
    pub fn half(car: &HalfCar) -> Result<Self, HarmonicError> {
        LinearHalfCar::new(car).map(Self::Half)
    }

    /// The one-passage gain `G` [N/m] at `speed` v [m/s] and road wavenumber Ω_w [rad/m].
    pub fn passage_gain(&self, speed: f64, wavenumber: f64) -> Result<Complex64, HarmonicError> {
        match self {
            Self::Quarter(q) => q.passage_gain(speed, wavenumber),
            Self::Half(h) => h.passage_gain(speed, wavenumber),
            Self::WheeledQuarter(q) => q.passage_gain(speed, wavenumber),
            Self::WheeledHalf(h) => h.passage_gain(speed, wavenumber),
        }
    }

    /// One passage's V and Δε for a road of wavenumber Ω_w [rad/m] at `speed` v [m/s] under
    /// `Δu = p·N`, `p` [m/N].
    pub fn amplification(
        &self,
        speed: f64,
        wavenumber: f64,
        p: f64,
    ) -> Result<Amplification, HarmonicError> {
        Ok(amplification(self.passage_gain(speed, wavenumber)?, p))
    }

    /// The linear per-pass growth factor `|1 + p G(k) f²|` [-] of wavenumber `k` [rad/m] at
    /// `speed` v [m/s], `p` [m/N], with the contact-patch factor `patch` f(k) [-]
    /// (see [`contact_patch_factor`]; 1 for point contact).
    pub fn growth_factor(
        &self,
        speed: f64,
        wavenumber: f64,
        p: f64,
        patch: f64,
    ) -> Result<f64, HarmonicError> {
        Ok(growth_factor(
            self.passage_gain(speed, wavenumber)?,
            p,
            patch,
        ))
    }
}

/// The result of one passage over a harmonic road: `û cos(Ω_w x + φ)` becomes
/// `V û cos(Ω_w x + φ + Δε)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Amplification {
    /// Amplification V = |1 + pG| [-].
    pub v: f64,
    /// Phase shift Δε = arg(1 + pG) [rad] in (−π, π]; exactly 0 or π when `1 + pG` is real.
    pub delta_eps: f64,
    /// The complex factor `1 + pG` [-].
    pub factor: Complex64,
}

/// V and Δε from the passage gain `gain` G [N/m] and the deformation factor `p` [m/N].
pub fn amplification(gain: Complex64, p: f64) -> Amplification {
    let factor = Complex64::new(1.0 + p * gain.re, p * gain.im);
    let delta_eps = if factor.im == 0.0 {
        // A real factor: no shift, or a flipped pattern (avoid atan2's −π for a −0 imaginary part).
        if factor.re < 0.0 {
            std::f64::consts::PI
        } else {
            0.0
        }
    } else {
        factor.im.atan2(factor.re)
    };
    Amplification {
        v: factor.re.hypot(factor.im),
        delta_eps,
        factor,
    }
}

/// The linear per-pass growth factor `|1 + p·G·f²|` [-] of one wavenumber, from its passage gain
/// `gain` G [N/m], `p` [m/N] and the contact-patch factor `patch` f [-].
pub fn growth_factor(gain: Complex64, p: f64, patch: f64) -> f64 {
    let s = p * patch * patch;
    (1.0 + s * gain.re).hypot(s * gain.im)
}

/// The uniform contact-patch factor `sinc(k a/2)` [-] (defined once, in the road crate).
pub use washboard_road::patch::contact_patch_factor;

/// Amplitude and phase tables `[k][j − 1]` (k = 0..=K vehicles, j = 1..=H) of a cascade.
pub type CascadeTables = (Vec<Vec<f64>>, Vec<Vec<f64>>);

/// The linear cascade of a road's harmonics over `vehicles` passages of a linear vehicle: each
/// passage multiplies harmonic j (wavenumber `j Ω_w`, `omega_w` [rad/m]) by
/// `1 + p G(j Ω_w) f_j l_j` (exact for a linear vehicle and the linear law, `p` [m/N]), with
/// `seen[j] = f_j` what the wheel sees of it (the patch's `sinc(j Ω_w a/2)`; 1 for point
/// contact) and `load[j] = l_j` the load window's factor (the patch's, or the cell mean
/// `sinc(j Ω_w Δx/2)` for point contact), index 0..=H, and `initial[j − 1]` the complex
/// coefficient `c_j` of harmonic j of the initial road. Amplitudes `2|c_j|/base`, phases
/// `arg c_j` [rad], at speed `speed` [m/s].
///
/// # Errors
/// `seen` or `load` shorter than H + 1, or a passage gain that does not exist (undamped
/// resonance).
#[allow(clippy::too_many_arguments)]
pub fn linear_cascade(
    vehicle: &LinearVehicle,
    speed: f64,
    omega_w: f64,
    p: f64,
    seen: &[f64],
    load: &[f64],
    initial: &[Complex64],
    vehicles: usize,
    base: f64,
) -> Result<CascadeTables, HarmonicError> {
    let harmonics = initial.len();
    for (name, factors) in [("seen", seen), ("load", load)] {
        if factors.len() <= harmonics {
            return Err(HarmonicError::InvalidParameter {
                name,
                value: factors.len() as f64,
                reason: "one factor per harmonic 0..=H",
            });
        }
    }
    let mut amps = vec![vec![0.0; harmonics]; vehicles + 1];
    let mut phases = vec![vec![0.0; harmonics]; vehicles + 1];
    for j in 1..=harmonics {
        let g = vehicle.passage_gain(speed, j as f64 * omega_w)?;
        let factor = Complex64::new(1.0, 0.0) + g * (p * seen[j] * load[j]);
        let mut u = initial[j - 1];
        for k in 0..=vehicles {
            amps[k][j - 1] = 2.0 * u.norm() / base;
            phases[k][j - 1] = u.arg();
            u *= factor;
        }
    }
    Ok((amps, phases))
}

#[cfg(test)]
mod tests {
    use super::*;
    use washboard_vehicle::Axle;

    fn car(d: f64, inertia: f64) -> HalfCar {
        HalfCar {
            mass: 700.0,
            inertia,
            front: Axle {
                distance: 1.2,
                suspension: Suspension::linear(25_000.0, d),
            },
            rear: Axle {
                distance: 1.4,
                suspension: Suspension::linear(22_000.0, d * 0.88),
            },
        }
    }

    /// The closed form against nalgebra's general solve of `(TᵀKT − Ω²M) q = TᵀK U`,
    /// `F = K (T q − U)` (the direct, cancellation-prone route; 1e-10 relative allows for it).
    #[test]
    fn closed_form_matches_direct_solve() {
        let c = car(1500.0, 900.0);
        let lc = LinearHalfCar::new(&c).unwrap();
        for &omega in &[0.3, 3.0, 7.1, 15.0, 60.0] {
            let h = lc.response(omega).unwrap();
            let kf = Complex64::new(lc.c_f, omega * lc.d_f);
            let kr = Complex64::new(lc.c_r, omega * lc.d_r);
            let t = Matrix2::new(1.0, lc.s_f, 1.0, -lc.s_r).map(|x| Complex64::new(x, 0.0));
            let k = Matrix2::new(kf, Complex64::ZERO, Complex64::ZERO, kr);
            let m = Matrix2::new(lc.mass, 0.0, 0.0, lc.inertia).map(|x| Complex64::new(x, 0.0));
            let a = t.transpose() * k * t - m * Complex64::new(omega * omega, 0.0);
            let q = a.lu().solve(&(t.transpose() * k)).unwrap();
            let direct = k * (t * q - Matrix2::identity());
            let err = (h - direct).norm() / direct.norm();
            assert!(err < 1e-10, "omega {omega}: rel err {err}");
            // Reciprocity: the unsymmetrised solve is symmetric to round-off too.
            assert!((direct[(0, 1)] - direct[(1, 0)]).norm() < 1e-10 * direct.norm());
        }
    }

    #[test]
    fn nonlinear_rejected() {
        let mut c = car(1000.0, 900.0);
        c.rear.suspension.friction = 50.0;
        assert!(matches!(
            LinearHalfCar::new(&c),
            Err(HarmonicError::NonlinearSuspension { axle: "rear", .. })
        ));
    }

    #[test]
    fn patch_factor_continuous_at_switch() {
        // Both branches of road's sinc agree at its switch point |z| = 1e-3 (k a = 2e-3) to
        // round-off (truncation z⁶/5040 ≈ 2e-22).
        let a = contact_patch_factor(2e-3 * (1.0 - 1e-12), 1.0);
        let b = contact_patch_factor(2e-3 * (1.0 + 1e-12), 1.0);
        assert!((a - b).abs() < 1e-15);
    }
}
