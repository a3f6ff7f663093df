//! Fourier coefficients of a piecewise-smooth 2π-periodic function, by composite Simpson on each
//! smooth piece (the reference the harmonic-balance tests compare against).

use num_complex::Complex64;
use std::f64::consts::PI;

/// One-sided Fourier coefficients `N_j = (1/π)∫ f e^{−ijθ}` (j ≥ 1), `N_0` = mean, j = 0..=`h`,
/// of `f` on [0, 2π), by composite Simpson on each smooth piece between the given breakpoints
/// (jumps or kinks of f; taken mod 2π). On a smooth piece Simpson's error is
/// O(h⁴ max|∂⁴(f e^{−ijθ})|) ≈ h⁴ j⁴ / 180 per unit length; with 20 000 panels per piece
/// (half-width h ≤ 1.6e-4) that is ~1e-12 for j ≤ 12. Each piece is evaluated strictly inside
/// its ends (one-sided limits at the jumps).
pub fn fourier_coefficients(
    f: &dyn Fn(f64) -> f64,
    breakpoints: &[f64],
    h: usize,
) -> Vec<Complex64> {
    let mut cuts: Vec<f64> = breakpoints.iter().map(|b| b.rem_euclid(2.0 * PI)).collect();
    cuts.push(0.0);
    cuts.push(2.0 * PI);
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-15);
    let panels = 20_000;
    let mut out = vec![Complex64::new(0.0, 0.0); h + 1];
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let dx = (b - a) / panels as f64;
        // Evaluate strictly inside the piece at its ends (one-sided limits) by a tiny inset.
        let inset = 1e-14 * (b - a);
        for k in 0..=2 * panels {
            let t = (a + k as f64 * dx / 2.0).clamp(a + inset, b - inset);
            let weight = if k == 0 || k == 2 * panels {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            } * dx
                / 6.0;
            let fv = f(t) * weight;
            for (j, o) in out.iter_mut().enumerate() {
                *o += fv * Complex64::from_polar(1.0, -(j as f64) * t);
            }
        }
    }
    for (j, o) in out.iter_mut().enumerate() {
        *o /= if j == 0 { 2.0 * PI } else { PI };
    }
    out
}
