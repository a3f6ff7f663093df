//! The classical fixed-step Runge–Kutta method of order 4 on a state of `N` numbers: the one
//! step every time-domain reference of the tests takes (the quarter car of [`crate::quarter_rk4`],
//! the half car of the paper's §2 tests, the wheeled quarter car of the exact path's tests).

/// One classical RK4 step of `y' = f(t, y)` from `(t, y)` by `h` (units of `t`):
/// `y + h/6 (k₁ + 2k₂ + 2k₃ + k₄)` with `k₁ = f(t, y)`, `k₂ = f(t + h/2, y + h/2 k₁)`,
/// `k₃ = f(t + h/2, y + h/2 k₂)`, `k₄ = f(t + h, y + h k₃)`. Local error O(h⁵) where `f` is
/// smooth, global error O(h⁴); exact where `y` is a cubic polynomial in `t`.
pub fn rk4_step<const N: usize>(
    f: impl Fn(f64, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    h: f64,
) -> [f64; N] {
    let add = |a: &[f64; N], b: &[f64; N], k: f64| -> [f64; N] {
        std::array::from_fn(|i| a[i] + k * b[i])
    };
    let k1 = f(t, y);
    let k2 = f(t + 0.5 * h, &add(y, &k1, 0.5 * h));
    let k3 = f(t + 0.5 * h, &add(y, &k2, 0.5 * h));
    let k4 = f(t + h, &add(y, &k3, h));
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

#[cfg(test)]
mod tests {
    use super::rk4_step;
    use crate::ForcedOscillator;

    /// `steps` RK4 steps of the forced oscillator from rest to `t_end`; the error against its
    /// exact solution (∞-norm).
    fn error(steps: usize, t_end: f64) -> f64 {
        let h = t_end / steps as f64;
        let mut y = [0.0, 0.0];
        for i in 0..steps {
            y = rk4_step(ForcedOscillator::rhs, i as f64 * h, &y, h);
        }
        let exact = ForcedOscillator::exact(t_end);
        (y[0] - exact[0]).abs().max((y[1] - exact[1]).abs())
    }

    #[test]
    fn converges_at_fourth_order_on_the_forced_oscillator() {
        // Halving h divides a fourth-order global error by 2⁴ = 16 (up to higher-order terms,
        // which shrink with h: between 14 and 18 at these step sizes).
        let errors: Vec<f64> = [50, 100, 200, 400].iter().map(|&n| error(n, 5.0)).collect();
        for w in errors.windows(2) {
            let ratio = w[0] / w[1];
            assert!((14.0..18.0).contains(&ratio), "{errors:?}");
        }
    }

    #[test]
    fn integrates_a_cubic_exactly() {
        // y′ = 3t² + 2t + 1 (y = t³ + t² + t) does not depend on y: RK4 is Simpson's rule
        // here, exact for cubics up to round-off.
        let f = |t: f64, _: &[f64; 1]| [3.0 * t * t + 2.0 * t + 1.0];
        let (t, h) = (0.7, 0.9);
        let y0 = t * t * t + t * t + t;
        let y1 = rk4_step(f, t, &[y0], h)[0];
        let exact = (t + h).powi(3) + (t + h).powi(2) + (t + h);
        assert!(
            (y1 - exact).abs() <= 4.0 * f64::EPSILON * exact,
            "{y1} vs {exact}"
        );
    }
}
