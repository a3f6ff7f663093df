//! Den Hartog's exact non-stop steady state of `m ẍ + d ẋ + c x + R sgn ẋ = F0 cos Ωt`.
//!
//! Derivation (J. P. Den Hartog, *Forced vibrations with combined Coulomb and viscous
//! friction*, Trans. ASME 53 (1931), APM-53-9). Seek the half-period symmetric motion
//! `x(t + T/2) = −x(t)`, `T = 2π/Ω`, with `ẋ > 0` on `(τ, τ + T/2)` and `ẋ(τ) = 0`. On that half
//! period the equation is linear with the constant friction `+R`: `x = x_p(t) − R/c + h(t)`,
//! `x_p = X cos(Ωt − φ)`, `X = F0/√((c − mΩ²)² + (dΩ)²)`, `φ = atan2(dΩ, c − mΩ²)`, and `h` a free
//! motion with state transition matrix `Φ(s)` (`e = (h, ḣ)` at τ). Using
//! `x_p(t + T/2) = −x_p(t)`, the symmetry condition `(x, ẋ)(τ + T/2) = −(x, ẋ)(τ)` becomes
//! `(Φ(T/2) + I) e = (2R/c, 0)`: `e` does not depend on τ. Then `ẋ(τ) = 0` gives
//! `XΩ sin(Ωτ − φ) = e₂`, two candidates for the switch phase Ωτ; the right one starts the
//! upward half with `ẍ(τ⁺) = (F0 cos Ωτ − R − c x(τ))/m > 0`. `Φ(s)` of `m ḧ + d ḣ + c h = 0`
//! (underdamped, δ = d/2m, ω_d = √(c/m − δ²)):
//! `h = e^{−δs}[h₀ cos ω_d s + (v₀ + δ h₀)/ω_d sin ω_d s]`,
//! `ḣ = e^{−δs}[v₀ cos ω_d s − (ω₀² h₀ + δ v₀)/ω_d sin ω_d s]`.
//!
//! **Assumptions, checked by [`DenHartog::solve`]:** underdamped (`d² < 4mc`), and a non-stop
//! motion (`|e₂| ≤ XΩ`, and `ẋ > 0` strictly inside the upward half period, sampled at 1000
//! points); otherwise the motion sticks and this closed form does not apply.

use std::f64::consts::PI;

/// The forced oscillator `m ẍ + d ẋ + c x + R sgn ẋ = F0 cos Ωt` (SI or dimensionless units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenHartogProblem {
    /// Mass m [kg].
    pub m: f64,
    /// Stiffness c [N/m].
    pub c: f64,
    /// Viscous damping d [N s/m].
    pub d: f64,
    /// Coulomb friction force R [N] (≥ 0).
    pub r: f64,
    /// Force amplitude F0 [N].
    pub f0: f64,
    /// Forcing frequency Ω [rad/s].
    pub omega: f64,
}

/// The problem with its exact non-stop steady state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenHartog {
    /// The problem.
    pub problem: DenHartogProblem,
    /// Amplitude X [m] of the frictionless particular response `X cos(Ωt − φ)`.
    pub amplitude: f64,
    /// Its phase lag φ [rad].
    pub phase: f64,
    /// A time τ [s] where ẋ = 0 and the upward half period begins.
    pub switch_time: f64,
    /// The free motion's state `(h, ḣ)` at τ.
    free: [f64; 2],
}

impl DenHartogProblem {
    /// `Φ(s)` of the free motion (row-major).
    fn transition(&self, s: f64) -> [[f64; 2]; 2] {
        let w02 = self.c / self.m;
        let delta = self.d / (2.0 * self.m);
        let wd = (w02 - delta * delta).sqrt();
        let (sn, cs, ex) = ((wd * s).sin(), (wd * s).cos(), (-delta * s).exp());
        [
            [ex * (cs + delta / wd * sn), ex * sn / wd],
            [-ex * w02 / wd * sn, ex * (cs - delta / wd * sn)],
        ]
    }

    /// The period T = 2π/Ω [s].
    pub fn period(&self) -> f64 {
        2.0 * PI / self.omega
    }
}

impl DenHartog {
    /// The exact non-stop steady state of `problem`; `None` where the assumptions of the module
    /// docs fail (overdamped, or the motion sticks).
    pub fn solve(problem: DenHartogProblem) -> Option<Self> {
        let p = problem;
        if p.d * p.d >= 4.0 * p.m * p.c {
            return None;
        }
        let k = p.c - p.m * p.omega * p.omega;
        let amplitude = p.f0 / (k * k + (p.d * p.omega).powi(2)).sqrt();
        let phase = (p.d * p.omega).atan2(k);
        let half = PI / p.omega;
        // (Φ(T/2) + I) e = (2R/c, 0), by Cramer's rule.
        let f = p.transition(half);
        let (a, b, c, d) = (f[0][0] + 1.0, f[0][1], f[1][0], f[1][1] + 1.0);
        let det = a * d - b * c;
        let rhs = 2.0 * p.r / p.c;
        let free = [d * rhs / det, -c * rhs / det];
        let s = free[1] / (amplitude * p.omega);
        if s.is_nan() || s.abs() > 1.0 {
            return None;
        }
        let mut switch_time = None;
        for psi in [s.asin(), PI - s.asin()] {
            let tau = ((psi + phase) / p.omega).rem_euclid(2.0 * half);
            let x0 = free[0] + amplitude * (p.omega * tau - phase).cos() - p.r / p.c;
            let acc = (p.f0 * (p.omega * tau).cos() - p.r - p.c * x0) / p.m;
            if acc > 0.0 {
                switch_time = Some(tau);
            }
        }
        let solution = Self {
            problem,
            amplitude,
            phase,
            switch_time: switch_time?,
            free,
        };
        let tau = solution.switch_time;
        let nonstop = (1..1000).all(|i| solution.state(tau + half * i as f64 / 1000.0)[1] > 0.0);
        nonstop.then_some(solution)
    }

    /// The exact state `(x, ẋ)` at time `t` [s].
    pub fn state(&self, t: f64) -> [f64; 2] {
        let p = &self.problem;
        let half = PI / p.omega;
        let s = (t - self.switch_time).rem_euclid(2.0 * half);
        let (s, sign) = if s < half { (s, 1.0) } else { (s - half, -1.0) };
        let tt = self.switch_time + s;
        let f = p.transition(s);
        let h = [
            f[0][0] * self.free[0] + f[0][1] * self.free[1],
            f[1][0] * self.free[0] + f[1][1] * self.free[1],
        ];
        let w = p.omega;
        [
            sign * (self.amplitude * (w * tt - self.phase).cos() - p.r / p.c + h[0]),
            sign * (-self.amplitude * w * (w * tt - self.phase).sin() + h[1]),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form satisfies its own equation: a central difference of ẋ equals
    /// `(F0 cos Ωt − d ẋ − c x − R)/m` on the upward half (error O(h²) ≈ 1e-10 at h = 1e-5).
    #[test]
    fn the_solution_satisfies_the_ode_and_repeats() {
        let p = DenHartogProblem {
            m: 1.0,
            c: 1.0,
            d: 0.2,
            r: 0.1,
            f0: 1.0,
            omega: 0.8,
        };
        let s = DenHartog::solve(p).unwrap();
        let half = 0.5 * p.period();
        let h = 1e-5;
        for i in 1..100 {
            let t = s.switch_time + half * i as f64 / 100.0;
            let [x, v] = s.state(t);
            let acc = (s.state(t + h)[1] - s.state(t - h)[1]) / (2.0 * h);
            let rhs = (p.f0 * (p.omega * t).cos() - p.d * v - p.c * x - p.r) / p.m;
            assert!((acc - rhs).abs() < 1e-8, "t = {t}: {acc} vs {rhs}");
        }
        // Periodic, ẋ(τ) = 0.
        let [x0, v0] = s.state(s.switch_time);
        let [x1, v1] = s.state(s.switch_time + p.period() - 1e-9);
        assert!((x1 - x0).abs() < 1e-8 && (v1 - v0).abs() < 1e-8);
        assert!(v0.abs() < 1e-14);
        // Sticking motion (large friction) is refused.
        assert!(DenHartog::solve(DenHartogProblem { r: 2.0, ..p }).is_none());
    }
}
