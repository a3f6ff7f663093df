//! The event search within one piece: end-value and rate tests of each switching function, the
//! sampled rate on the Taylor series where a crossing could hide, and root location.

use super::build::{Taylor, poly, shift};
use super::{ExactWheeledQuarterCar, ModeData, PieceRoad, RATE_SAMPLES, TAYLOR_TERMS};
use crate::newton::safeguarded_newton;
use nalgebra::Vector4;

/// The Taylor series of the motion about the current piece point, with the road monomials
/// shifted there.
pub(crate) struct Local {
    pub(crate) series: Taylor,
    pub(crate) u: [f64; 4],
    pub(crate) q: [f64; 4],
}

impl Local {
    /// The series about piece time `s`, good up to `s + tau` (`k` terms for `ρ tau`).
    pub(crate) fn new(md: &ModeData, z: &Vector4<f64>, pr: &PieceRoad, s: f64, k: usize) -> Self {
        let u = shift(&pr.u, s);
        let q = shift(&pr.q, s);
        Self {
            series: Taylor::new(md, z, &q, k),
            u,
            q,
        }
    }
}

/// The switching functions' `(g, ġ)` at the current piece point, carried from the end of one
/// whole piece to the start of the next (the state and the road's `u, u̇` are continuous there)
/// while the mode holds.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct GCache {
    pub(crate) valid: bool,
    pub(crate) g: [(f64, f64); 4],
    pub(crate) next: [(f64, f64); 4],
}

/// The earliest zero of a switching function found in a piece.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Found {
    /// Piece time of the zero [s].
    pub(crate) s: f64,
    /// Index of the function in the mode's list.
    pub(crate) index: usize,
    /// True when the function was already negative at the start (a jump of the road's
    /// derivatives at a knot, or a start state off the mode's region).
    pub(crate) immediate: bool,
}

impl ExactWheeledQuarterCar {
    /// The road's `(u, u̇, q, q̇)` at piece time `s`.
    #[inline(always)]
    pub(crate) fn road_at(pr: &PieceRoad, s: f64) -> (f64, f64, f64, f64) {
        let (u, ud) = poly(&pr.u, s);
        let (q, qd) = poly(&pr.q, s);
        (u, ud, q, qd)
    }

    /// Searches `(s_a, s_b]` of mode `md` from `z_a` (end state `z_b`) for the earliest zero of
    /// a switching function not masked by `skip`; sets up `local` (the Taylor series about
    /// `s_a`) when a function needs the interior search. Counts pieces whose sampled rate
    /// changed sign more than once in `refined`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn search(
        &self,
        md: &ModeData,
        z_a: &Vector4<f64>,
        s_a: f64,
        z_b: &Vector4<f64>,
        s_b: f64,
        pr: &PieceRoad,
        skip: u8,
        local: &mut Option<Local>,
        refined: &mut usize,
        cache: &mut GCache,
    ) -> Option<Found> {
        let (ua, uda, qa, qda) = if cache.valid {
            (0.0, 0.0, 0.0, 0.0)
        } else {
            Self::road_at(pr, s_a)
        };
        let (ub, udb, qb, qdb) = Self::road_at(pr, s_b);
        let dt = s_b - s_a;
        let mut best: Option<Found> = None;
        for (i, (_, sw)) in md.switches.iter().enumerate() {
            if skip & (1 << i) != 0 {
                continue;
            }
            let (ga, gda) = if cache.valid {
                cache.g[i]
            } else {
                let (ga, gda) = sw.value_rate(z_a, ua, uda, qa, qda);
                // (the noise only where the sign could be rounding)
                if ga < 0.0 && ga < -sw.noise(z_a, ua, qa) {
                    cache.valid = false;
                    return Some(Found {
                        s: s_a,
                        index: i,
                        immediate: true,
                    });
                }
                (ga, gda)
            };
            let (gb, gdb) = sw.value_rate(z_b, ub, udb, qb, qdb);
            cache.next[i] = (gb, gdb);
            if !needs_search(ga, gda, gb, gdb, dt) {
                continue;
            }
            let nb = sw.noise(z_b, ub, qb);
            let loc = local.get_or_insert_with(|| Local::new(md, z_a, pr, s_a, self.terms(dt)));
            let g = loc.series.switch_series(sw, &loc.u, &loc.q);
            let mut gd = [0.0; TAYLOR_TERMS];
            for j in 0..loc.series.k {
                gd[j] = (j + 1) as f64 * g[j + 1];
            }
            let n = RATE_SAMPLES + 1;
            let mut prev_s = 0.0;
            let mut prev_rate = gda;
            let mut changes = 0;
            let mut bracket = None;
            for k in 1..=n {
                let sk = dt * k as f64 / n as f64;
                let (mut gk, gdk) = poly(&g, sk);
                if k == n {
                    gk = gk.min(gb);
                }
                if gk < -nb {
                    bracket = Some((prev_s, sk));
                    break;
                }
                if prev_rate < 0.0 && gdk > 0.0 {
                    let m = root(&gd, prev_s, sk, -1.0, self.tolerance(pr));
                    if poly(&g, m).0 < -nb {
                        bracket = Some((prev_s, m));
                        break;
                    }
                }
                if (prev_rate < 0.0) != (gdk < 0.0) {
                    changes += 1;
                }
                prev_s = sk;
                prev_rate = gdk;
            }
            if changes > 1 {
                *refined += 1;
            }
            if let Some((lo, hi)) = bracket {
                let s = s_a + root(&g, lo, hi, 1.0, self.tolerance(pr));
                if best.is_none_or(|b| s < b.s) {
                    best = Some(Found {
                        s,
                        index: i,
                        immediate: false,
                    });
                }
            }
        }
        best
    }

    /// Whether a whole piece of mode `md` from a start whose switching functions are known
    /// (`cache.valid`) to the end state `z_b` at piece time `s_b` has nothing for [`Self::search`]
    /// to look into ([`needs_search`] false for every function). Then `search` would return
    /// `None` at once (its first tests, on the same numbers), and the end values are in
    /// `cache.next`.
    #[inline(always)]
    pub(crate) fn whole_piece_is_clean(
        &self,
        md: &ModeData,
        z_b: &Vector4<f64>,
        s_b: f64,
        pr: &PieceRoad,
        cache: &mut GCache,
    ) -> bool {
        debug_assert!(cache.valid);
        let (ub, udb, qb, qdb) = Self::road_at(pr, s_b);
        for (i, (_, sw)) in md.switches.iter().enumerate() {
            let (ga, gda) = cache.g[i];
            let (gb, gdb) = sw.value_rate(z_b, ub, udb, qb, qdb);
            cache.next[i] = (gb, gdb);
            if needs_search(ga, gda, gb, gdb, s_b) {
                return false;
            }
        }
        true
    }

    /// Taylor terms for a span `tau` of a piece.
    #[inline]
    pub(crate) fn terms(&self, tau: f64) -> usize {
        super::build::terms(self.rho * tau)
    }

    /// The time tolerance of event location: `1e-13·(t + h)` (as the 1-DoF path).
    #[inline(always)]
    fn tolerance(&self, pr: &PieceRoad) -> f64 {
        1e-13 * (pr.t0 + self.half)
    }
}

/// Whether a switching function with values and rates `(g_a, ġ_a)`, `(g_b, ġ_b)` at the ends of
/// a piece of length `dt` needs the interior search: it ends negative, its rate turns from
/// falling to rising, or its Hermite interpolant dips near zero ([`hermite_dips`]).
#[inline(always)]
fn needs_search(ga: f64, gda: f64, gb: f64, gdb: f64, dt: f64) -> bool {
    gb < 0.0 || (gda < 0.0 && gdb > 0.0) || hermite_dips(ga, gda, gb, gdb, dt)
}

/// The screen for a hidden double crossing: true when the cubic Hermite interpolant of `g` on
/// the piece (end values and rates) has an interior local minimum within [`DIP_MARGIN`] of its
/// scale `|g_a| + |g_b| + Δt(|ġ_a| + |ġ_b|)` from zero. The interpolant differs from `g` by at
/// most `(ρΔt)⁴/384 < 2e-4` of that scale at `ρΔt ≤ MAX_RHO_L`, so a dip of `g` to zero cannot
/// pass the screen.
#[inline]
fn hermite_dips(ga: f64, gda: f64, gb: f64, gdb: f64, dt: f64) -> bool {
    let a = dt * gda;
    let c = dt * gdb + a - 2.0 * (gb - ga);
    let b = gb - ga - a - c;
    let scale = ga.abs() + gb.abs() + dt * (gda.abs() + gdb.abs());
    // The Hermite basis: p = H₀₀ g_a + H₀₁ g_b + H₁₀ Δt ġ_a + H₁₁ Δt ġ_b with H₀₀, H₀₁ ≥ 0
    // summing to 1 and |H₁₀|, |H₁₁| ≤ 4/27: no dip below min(g_a, g_b) − (4/27) Δt (|ġ_a| + |ġ_b|).
    if ga.min(gb) - (4.0 / 27.0) * dt * (gda.abs() + gdb.abs()) >= DIP_MARGIN * scale {
        return false;
    }
    // p'(θ) = a + 2bθ + 3cθ²; a local minimum where p' = 0 and p'' = 2b + 6cθ > 0
    let disc = b * b - 3.0 * a * c;
    if disc < 0.0 {
        return false;
    }
    let roots = if c != 0.0 {
        let r = disc.sqrt();
        [(-b - r) / (3.0 * c), (-b + r) / (3.0 * c)]
    } else if b != 0.0 {
        [-a / (2.0 * b), f64::NAN]
    } else {
        return false;
    };
    roots.iter().any(|&t| {
        t > 0.0 && t < 1.0 && 2.0 * b + 6.0 * c * t > 0.0 && {
            ga + t * (a + t * (b + t * c)) < DIP_MARGIN * scale
        }
    })
}

/// See [`hermite_dips`]: 50× the interpolant's error bound.
const DIP_MARGIN: f64 = 1e-2;

/// Root in `(lo, hi]` of `sign·p(s)` (monomials `p`), where `sign·p(lo) ≥ 0` is taken as
/// positive and `sign·p(hi) < 0`: safeguarded Newton with bisection, to `tol`.
pub(crate) fn root(p: &[f64], lo0: f64, hi0: f64, sign: f64, tol: f64) -> f64 {
    safeguarded_newton(lo0, hi0, tol, |t| {
        let (v, d) = poly(p, t);
        (sign * v, sign * d)
    })
}
