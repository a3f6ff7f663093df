//! The undamped oscillator forced at twice its natural frequency, `ẍ + x = cos 2t`, with its
//! exact solution from rest: the smooth non-autonomous test problem of the integrator's tests
//! and benches and of [`crate::rk4_step`]'s convergence check.

/// `ẍ + x = cos 2t` (time in s, `x` in m) as the first-order system of `(x, ẋ)`. From
/// `x(0) = ẋ(0) = 0` the exact solution is `x = (cos t − cos 2t)/3` (the particular part
/// `cos 2t / (1 − 4)`, the homogeneous part fixed by the initial conditions).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ForcedOscillator;

impl ForcedOscillator {
    /// The right-hand side `(ẋ, ẍ) = (v, −x + cos 2t)` at time `t` [s] and state `[x, v]`.
    pub fn rhs(t: f64, y: &[f64; 2]) -> [f64; 2] {
        [y[1], -y[0] + (2.0 * t).cos()]
    }

    /// The exact state `[x, ẋ]` [m, m/s] at time `t` [s] from rest at t = 0.
    pub fn exact(t: f64) -> [f64; 2] {
        [
            (t.cos() - (2.0 * t).cos()) / 3.0,
            (-t.sin() + 2.0 * (2.0 * t).sin()) / 3.0,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::ForcedOscillator;

    #[test]
    fn the_exact_solution_starts_at_rest_and_satisfies_the_equation() {
        assert_eq!(ForcedOscillator::exact(0.0), [0.0, 0.0]);
        // ẍ by central differences of ẋ against the right-hand side
        for t in [0.3, 1.7, 4.2] {
            let h = 1e-5;
            let (a, b) = (
                ForcedOscillator::exact(t - h),
                ForcedOscillator::exact(t + h),
            );
            let acc = (b[1] - a[1]) / (2.0 * h);
            let rhs = ForcedOscillator::rhs(t, &ForcedOscillator::exact(t));
            assert!((acc - rhs[1]).abs() < 1e-8, "t = {t}: {acc} vs {}", rhs[1]);
            let vel = (b[0] - a[0]) / (2.0 * h);
            assert!((vel - rhs[0]).abs() < 1e-8);
        }
    }
}
