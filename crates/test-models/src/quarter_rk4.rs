//! The dimensionless quarter car `x'' + βx' + ζβ|x'| + r·s(x') + x = η² cos(ητ)` driven to its
//! periodic steady state by fixed-step classical RK4: the time-domain reference of the
//! multi-harmonic-balance tests, returned as the harmonics of `x` over the last period with the
//! periodicity residual (the reference checks itself; see each function for its error).

use crate::rk4::rk4_step;
use num_complex::Complex64;
use std::f64::consts::PI;

/// The dimensionless groups of the reference ODE (the module docs): damping β, bilinear
/// asymmetry ζ, friction r, speed η.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuarterCarOde {
    /// Damping β = d/(m ω0) [-].
    pub beta: f64,
    /// Bilinear asymmetry ζ of the damper [-].
    pub zeta: f64,
    /// Friction r = R/(c û) [-].
    pub r: f64,
    /// Frequency ratio η = Ω/ω0 [-].
    pub eta: f64,
}

/// A reference steady state: harmonics 0..=h of `x` over the last period (`[0]` the mean, then
/// the complex amplitudes `A_j` of `Σ Re(A_j e^{ijητ})`) and the change of `(x, x')` over that
/// period (∞-norm).
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyReference {
    /// Harmonics 0..=h of x.
    pub harmonics: Vec<Complex64>,
    /// Periodicity residual.
    pub residual: f64,
}

impl QuarterCarOde {
    /// The acceleration x'' at (τ, x, x') with the friction term `r·s` given.
    fn acceleration(&self, t: f64, x: f64, v: f64, friction: f64) -> f64 {
        let (beta, eta) = (self.beta, self.eta);
        eta * eta * (eta * t).cos() - beta * v - self.zeta * beta * v.abs() - self.r * friction - x
    }

    /// One classical RK4 step of length `h` from `(t, x, v)`, the friction law `s(x')` given.
    fn step(&self, s: &dyn Fn(f64) -> f64, t: f64, (x, v): (f64, f64), h: f64) -> (f64, f64) {
        let f = |t: f64, z: &[f64; 2]| [z[1], self.acceleration(t, z[0], z[1], s(z[1]))];
        let [x, v] = rk4_step(f, t, &[x, v], h);
        (x, v)
    }

    /// The steady state with a smooth friction law `s(x')` (or none: `r = 0`; no sticking), from
    /// rest, `m` fixed steps per period for `periods` periods. RK4's local error is O(step⁵) on
    /// smooth stretches and O(step³) on the two steps per period containing a kink of |x'| (the
    /// solution is C¹ in (x, x') there), so m = 2^15 gives ~1e-11.
    pub fn smooth_steady(
        &self,
        friction: &dyn Fn(f64) -> f64,
        m: usize,
        periods: usize,
        h: usize,
    ) -> SteadyReference {
        let dt = 2.0 * PI / self.eta / m as f64;
        self.drive(m, periods, h, |t, z| self.step(friction, t, z, dt))
    }

    /// The steady state with exact Coulomb friction `r·sgn(x')` in non-stop motion: RK4 with
    /// the friction sign fixed per mode; a step whose end has the other sign of x' is redone by
    /// bisection on its length down to the crossing (to 1e-15 in τ), the mode flips and the
    /// step goes on. Panics if the motion would stick (the new mode must accelerate away from
    /// x' = 0): the reference is for non-stop cases only. Starts slipping upwards from rest.
    pub fn coulomb_steady(&self, m: usize, periods: usize, h: usize) -> SteadyReference {
        let dt = 2.0 * PI / self.eta / m as f64;
        let sign = std::cell::Cell::new(1.0_f64);
        self.drive(m, periods, h, |t0, mut z| {
            let (mut t, mut left) = (t0, dt);
            loop {
                let s = sign.get();
                let law = move |_: f64| s;
                let (x1, v1) = self.step(&law, t, z, left);
                if v1 * s >= 0.0 {
                    return (x1, v1);
                }
                // Crossing inside: bisect the sub-step length for x'(τ) = 0.
                let (mut lo, mut hi) = (0.0, left);
                while hi - lo > 1e-15 {
                    let mid = 0.5 * (lo + hi);
                    if self.step(&law, t, z, mid).1 * s >= 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                z = (self.step(&law, t, z, hi).0, 0.0);
                t += hi;
                left -= hi;
                sign.set(-s);
                assert!(
                    self.acceleration(t, z.0, 0.0, -s) * -s > 0.0,
                    "the reference sticks at t = {t}"
                );
            }
        })
    }

    /// Drives `periods` periods of `m` steps by `advance(τ, (x, x'))` from rest and samples the
    /// last one.
    fn drive(
        &self,
        m: usize,
        periods: usize,
        h: usize,
        mut advance: impl FnMut(f64, (f64, f64)) -> (f64, f64),
    ) -> SteadyReference {
        let dt = 2.0 * PI / self.eta / m as f64;
        let mut z = (0.0, 0.0);
        let mut start = z;
        let mut samples = Vec::with_capacity(m);
        for p in 0..periods {
            let last = p == periods - 1;
            if last {
                start = z;
            }
            for k in 0..m {
                if last {
                    samples.push(z.0);
                }
                z = advance((p * m + k) as f64 * dt, z);
            }
        }
        SteadyReference {
            harmonics: sampled_harmonics(&samples, h),
            residual: (z.0 - start.0).abs().max((z.1 - start.1).abs()),
        }
    }
}

/// Harmonics 0..=h of one period sampled at `m` equal steps (the periodic rectangle rule: the
/// mean, then `2/m Σ x_n e^{−2πijn/m}`). For x of class C² with a jump in x''' the coefficients
/// fall as 1/k⁴, so the folding error at m = 2^13 samples is below 1e-15.
pub fn sampled_harmonics(samples: &[f64], h: usize) -> Vec<Complex64> {
    let m = samples.len() as f64;
    (0..=h)
        .map(|j| {
            let s: Complex64 = samples
                .iter()
                .enumerate()
                .map(|(n, x)| x * Complex64::from_polar(1.0, -(j as f64) * 2.0 * PI * n as f64 / m))
                .sum();
            s * if j == 0 { 1.0 / m } else { 2.0 / m }
        })
        .collect()
}
