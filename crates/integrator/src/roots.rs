//! Bracketed root finding (Illinois variant of regula falsi) and Gauss–Legendre quadrature.

/// Root of `g` in `[a, b]` where `g(a) = ga` and `g(b) = gb` have opposite signs (or `ga == 0`).
///
/// Illinois method (Dowell & Jarratt 1971): superlinear (order ≈ 1.44) and never leaves the
/// bracket. Returns the final bracket `(left, right)` with `g(left)` of the sign of `ga` (or 0) and
/// `g(right)` of the sign of `gb`; its width is at most `xtol` unless `max_iter` iterations
/// ran out (they do not for any continuous `g`: 200 iterations of a bracketing method that
/// halves at worst every third iteration exceed the f64 resolution).
pub fn illinois<G: FnMut(f64) -> f64>(
    mut g: G,
    mut a: f64,
    mut b: f64,
    mut ga: f64,
    mut gb: f64,
    xtol: f64,
) -> (f64, f64) {
    if ga == 0.0 {
        return (a, a);
    }
    if gb == 0.0 {
        return (b, b);
    }
    let mut side = 0i8;
    for _ in 0..200 {
        if (b - a).abs() <= xtol {
            break;
        }
        let mut c = (a * gb - b * ga) / (gb - ga);
        // keep c strictly inside so the bracket shrinks; fall back to bisection
        if !(c > a.min(b) && c < a.max(b) && c.is_finite()) {
            c = 0.5 * (a + b);
        }
        let gc = g(c);
        if gc == 0.0 {
            return (c, c);
        }
        if (gc > 0.0) == (gb > 0.0) {
            b = c;
            gb = gc;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            ga = gc;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
    }
    (a, b)
}

/// Nodes and weights of the `n`-point Gauss–Legendre rule on `[-1, 1]` (exact for polynomials of
/// degree `2n − 1`), by Newton's method on the Legendre polynomial `P_n` from the Chebyshev-like
/// initial guesses `cos(π (i + 3/4) / (n + 1/2))`.
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * z * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 {
                1.0
            } else if n == 1 {
                z
            } else {
                p1
            };
            let pm = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (z * pn - pm) / (z * z - 1.0);
            let dz = pn / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    (x, w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn illinois_finds_cos_root() {
        let (a, b) = illinois(f64::cos, 1.0, 2.0, 1f64.cos(), 2f64.cos(), 1e-14);
        // π/2 is the only root of cos in [1, 2]; 1e-14 is the requested bracket width
        assert!((a - std::f64::consts::FRAC_PI_2).abs() <= 2e-14);
        assert!((b - std::f64::consts::FRAC_PI_2).abs() <= 2e-14);
    }

    #[test]
    fn gauss_legendre_integrates_degree_2n_minus_1_exactly() {
        let (x, w) = gauss_legendre(8);
        // ∫_{-1}^{1} t^14 dt = 2/15; ∫ t^16 is not exact for 8 points (degree > 15)
        let s: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(14)).sum();
        // round-off of 8 terms of size ≤ 1: a few ulp
        assert!((s - 2.0 / 15.0).abs() <= 1e-15);
        let ws: f64 = w.iter().sum();
        assert!((ws - 2.0).abs() <= 1e-14, "{ws}");
    }
}
