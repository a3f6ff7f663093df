//! The sign changes of a switching function on an interval, found by splitting the interval
//! where its derivatives change sign until the function is monotone on every piece, then
//! bracketing and polishing (safeguarded Newton with bisection) on each piece.

/// A switching function's value and its first two derivatives at one time: `[g, ġ, g̈]`.
pub(super) type Jet = [f64; 3];

/// The most sign changes kept (a function whose `level`-th derivative changes sign at most once
/// has at most `level + 1` roots; 8 is room for `level ≤ 2`).
const MAX_ROOTS: usize = 8;

/// Sign changes of `g` on `[a, b]`, in time order: `(τ, falling)` where `falling` means `g` goes
/// from `≥ 0` to `< 0`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Roots {
    list: [(f64, bool); MAX_ROOTS],
    len: usize,
}

impl Roots {
    fn new() -> Self {
        Self {
            list: [(0.0, false); MAX_ROOTS],
            len: 0,
        }
    }

    fn push(&mut self, root: (f64, bool)) {
        if self.len < MAX_ROOTS {
            self.list[self.len] = root;
            self.len += 1;
        }
    }

    /// The roots found, in time order.
    pub(super) fn as_slice(&self) -> &[(f64, bool)] {
        &self.list[..self.len]
    }

    /// The first falling root after `after` [s].
    pub(super) fn first_falling(&self, after: f64) -> Option<f64> {
        self.as_slice()
            .iter()
            .find(|(t, falling)| *falling && *t > after)
            .map(|r| r.0)
    }
}

/// The sign changes of `eval(τ)[0]` on `[a, b]`, where `eval(τ)[level]` (`level` 1 or 2)
/// changes sign at most once on `[a, b]` (**assumption**, stated by the caller: a homogeneous
/// solution on a piece shorter than its half period, or a polynomial of degree `level`), located
/// to `tol` [s]. A value of exactly zero counts as non-negative.
///
/// Inlined, so that the common case (no sign change at either end: nothing inside) costs the
/// two end evaluations only, without a call or a copy of the empty list; the search itself is
/// [`split_and_polish`].
#[inline(always)]
pub(super) fn sign_changes(
    eval: impl Fn(f64) -> Jet,
    a: f64,
    b: f64,
    level: usize,
    tol: f64,
) -> Roots {
    // Where the function and every derivative up to `level` have the same sign at both ends,
    // no derivative changes sign inside (the assumption) and so neither does the function:
    // the split below would find nothing (the common case: most pieces have no event).
    if keeps_signs(eval(a), eval(b), level) {
        return Roots::new();
    }
    split_and_polish(eval, a, b, level, tol)
}

/// Whether a switching function whose `level`-th derivative changes sign at most once on an
/// interval (the assumption of [`sign_changes`]) keeps its sign there: true where it and each
/// derivative up to `level` have the same sign at both ends (`ja`, `jb`; zero counts as
/// non-negative), since then no derivative changes sign inside and so neither does the
/// function.
#[inline(always)]
pub(super) fn keeps_signs(ja: Jet, jb: Jet, level: usize) -> bool {
    (0..=level.min(2)).all(|l| (ja[l] >= 0.0) == (jb[l] >= 0.0))
}

/// [`sign_changes`]`(…).first_falling(after)`, without the list in the common case: inlined,
/// so that a piece without a sign change returns `None` from the two end evaluations alone.
#[inline(always)]
pub(super) fn first_falling(
    eval: impl Fn(f64) -> Jet,
    (a, b): (f64, f64),
    level: usize,
    tol: f64,
    after: f64,
) -> Option<f64> {
    if keeps_signs(eval(a), eval(b), level) {
        return None;
    }
    split_and_polish(eval, a, b, level, tol).first_falling(after)
}

/// The search of [`sign_changes`] where the ends do not rule a sign change out: split where
/// the derivatives change sign, then polish each sign change of the function. Each breakpoint's
/// jet is evaluated once and kept with it (`eval` is a pure function: the same values as
/// evaluated again).
#[inline(never)]
fn split_and_polish(eval: impl Fn(f64) -> Jet, a: f64, b: f64, level: usize, tol: f64) -> Roots {
    // Breakpoints (with their jets) between which every derivative below the current level
    // keeps its sign.
    let mut points = [(0.0, [0.0; 3]); MAX_ROOTS];
    let mut n = 2;
    points[0] = (a, eval(a));
    points[1] = (b, eval(b));
    for lev in (1..=level.min(2)).rev() {
        let mut next = [(0.0, [0.0; 3]); MAX_ROOTS];
        let mut m = 0;
        for i in 0..n - 1 {
            let ((p, jp), (q, jq)) = (points[i], points[i + 1]);
            next[m] = points[i];
            m += 1;
            if (jp[lev] >= 0.0) != (jq[lev] >= 0.0) && m < MAX_ROOTS - 1 {
                let jet = |t: f64| {
                    let j = eval(t);
                    (j[lev], j.get(lev + 1).copied())
                };
                let r = polish(jet, (p, jp[lev] >= 0.0), q, tol);
                if r > p && r < q {
                    next[m] = (r, eval(r));
                    m += 1;
                }
            }
        }
        next[m] = points[n - 1];
        m += 1;
        points = next;
        n = m;
    }
    let mut roots = Roots::new();
    for i in 0..n - 1 {
        let ((p, jp), (q, jq)) = (points[i], points[i + 1]);
        let (gp, gq) = (jp[0], jq[0]);
        if (gp >= 0.0) != (gq >= 0.0) {
            let jet = |t: f64| {
                let j = eval(t);
                (j[0], Some(j[1]))
            };
            let r = polish(jet, (p, gp >= 0.0), q, tol);
            roots.push((r, gp >= 0.0));
        }
    }
    roots
}

/// The root of a monotone function in `[lo, hi]` (its value and, where known, its derivative
/// from `jet`; `lo_nonneg`: its value at `lo` is `≥ 0`, and at `hi` of the other sign) to `tol`
/// [s]: Newton while it stays in the bracket and its steps at least halve, bisection otherwise
/// (and where the derivative is not given); a Newton step within the tolerance is followed by
/// an iterate across the root, which closes the bracket. Returns the end of the bracket on the side where
/// `f < 0` starts or ends, so the root's sign test is consistent.
fn polish(
    jet: impl Fn(f64) -> (f64, Option<f64>),
    (lo, lo_nonneg): (f64, bool),
    hi: f64,
    tol: f64,
) -> f64 {
    let (mut a, mut b) = (lo, hi);
    let mut t = 0.5 * (a + b);
    let mut last_step = b - a;
    for _ in 0..200 {
        let (g, dg) = jet(t);
        if (g >= 0.0) == lo_nonneg {
            a = t;
        } else {
            b = t;
        }
        if b - a <= tol {
            break;
        }
        let newton = dg.map(|d| t - g / d);
        match newton {
            Some(tn) if tn.is_finite() && tn > a && tn < b && (tn - t).abs() <= 0.5 * last_step => {
                last_step = (tn - t).abs();
                // Newton converges from one side, leaving the bracket's other end where it
                // was: once its step is within the tolerance, the next iterate is put half a
                // tolerance past the root's estimate, on the other side, to close the bracket.
                t = if last_step < 0.5 * tol {
                    let across = if t == a {
                        tn + 0.5 * tol
                    } else {
                        tn - 0.5 * tol
                    };
                    across.clamp(a, b)
                } else {
                    tn
                };
            }
            _ => {
                last_step = b - a;
                t = 0.5 * (a + b);
            }
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_roots_of_a_cubic_with_three_are_found_in_order() {
        // (t − 0.1)(t − 0.5)(t − 0.8): rises through 0.1 and 0.8, falls through 0.5.
        let eval = |t: f64| {
            let (a, b, c) = (0.1, 0.5, 0.8);
            let g = (t - a) * (t - b) * (t - c);
            let g1 = (t - b) * (t - c) + (t - a) * (t - c) + (t - a) * (t - b);
            let g2 = 2.0 * ((t - a) + (t - b) + (t - c));
            [g, g1, g2]
        };
        let r = sign_changes(eval, 0.0, 1.0, 2, 1e-15);
        let got = r.as_slice();
        assert_eq!(got.len(), 3);
        for ((t, falling), (want, wf)) in got.iter().zip([(0.1, false), (0.5, true), (0.8, false)])
        {
            assert!((t - want).abs() < 1e-14, "{t} vs {want}");
            assert_eq!(*falling, wf);
        }
        assert_eq!(r.first_falling(0.0), Some(got[1].0));
        assert_eq!(r.first_falling(0.6), None);
    }
}
