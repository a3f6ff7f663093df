//! The safeguarded Newton iteration with bisection both exact propagators locate their events
//! with (slip reversals, stick exits, contact changes), defined once.

/// Root in `(lo0, hi0]` of `g(t)`, given by `eval(t) = (g, g')` [any units of `g`; `t` in the
/// caller's time or parameter unit], where `g(lo0) ≥ 0` is taken as positive and `g(hi0) < 0`:
/// Newton is accepted while it stays in the bracket and its steps at least halve, otherwise the
/// bracket is bisected; stops when the bracket is within `tol` (its midpoint) or a Newton step
/// is below `tol / 4` (that step's end), after 200 iterations at the most.
#[inline(always)]
pub(crate) fn safeguarded_newton(
    lo0: f64,
    hi0: f64,
    tol: f64,
    eval: impl Fn(f64) -> (f64, f64),
) -> f64 {
    let (mut lo, mut hi) = (lo0, hi0);
    let mut t = 0.5 * (lo + hi);
    let mut last_step = hi - lo;
    for _ in 0..200 {
        let (g, gd) = eval(t);
        if g > 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        if hi - lo <= tol {
            break;
        }
        let tn = t - g / gd;
        let step = (tn - t).abs();
        if tn.is_finite() && tn >= lo && tn <= hi && step <= 0.5 * last_step {
            if step <= 0.25 * tol {
                return tn;
            }
            last_step = step;
            t = tn;
        } else {
            last_step = hi - lo;
            t = 0.5 * (lo + hi);
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::safeguarded_newton;

    #[test]
    fn finds_the_square_root_of_two_to_the_tolerance() {
        // g(t) = 2 − t² is positive at 1 and negative at 2; its root is √2.
        let r = safeguarded_newton(1.0, 2.0, 1e-14, |t| (2.0 - t * t, -2.0 * t));
        assert!((r - 2f64.sqrt()).abs() <= 1e-14, "{r}");
    }

    #[test]
    fn bisects_where_newton_leaves_the_bracket() {
        // cos t on (0, 3] (root π/2); c − t³ on (−1, 1] starts at t = 0, where g' = 0 sends
        // Newton to infinity, so the first step must bisect (root c^(1/3)).
        let r = safeguarded_newton(0.0, 3.0, 1e-13, |t| (t.cos(), -t.sin()));
        assert!((r - std::f64::consts::FRAC_PI_2).abs() <= 1e-13, "{r}");
        let c = 0.001f64;
        let r = safeguarded_newton(-1.0, 1.0, 1e-13, |t| (c - t * t * t, -3.0 * t * t));
        assert!((r - c.cbrt()).abs() <= 1e-12, "{r}");
    }
}
