//! The common piece of a half step without an event, in slip or in flight: the screens that rule
//! every event out from the piece's ends, and the end state, without the event searches.
//!
//! Each screen is the first test of the corresponding search in [`super::segment`]
//! ([`keeps_signs`] on the same switching functions at the same ends, under the same
//! assumption), so a piece taken here is one on which that search finds nothing and its
//! segment would end at the piece's end with the same closed form. Where a derivative changes
//! sign inside (an extremum of the function, far from zero on most pieces) the function is
//! also cleared by a bound of its second derivative ([`bounded_away`]):
//! - in slip, `N` and `w` are an affine function of τ plus a linear form of the homogeneous
//!   part `ξ(τ) = e^{Aτ} ξ(t)`, whose second derivative `A² e^{Aτ} ξ(t)` is bounded in the
//!   ∞-norm by `‖A²‖ e^{‖A‖ Δ} ‖ξ(t)‖` over a piece of length `Δ`;
//! - in flight, `x_free − x`, `N_g` and `w` are polynomials whose second derivatives are linear
//!   in τ, so their largest modulus is at an end.

use super::super::HalfRoad;
use super::ExactFlightQuarterCar;
use super::roots::keeps_signs;
use super::segment::{Acc, Phase, Rel};

impl ExactFlightQuarterCar {
    /// Propagates `rel` over the piece `(t, tb)` [s] of the half step `hr` where its start is
    /// not an event's instant and no event can happen on it; returns false, with `rel` and
    /// `acc` untouched, where one might (the caller then searches).
    #[inline(always)]
    pub(super) fn clean_piece(
        &self,
        rel: &mut Rel,
        hr: &HalfRoad,
        (t, tb): (f64, f64),
        acc: &mut Acc,
    ) -> bool {
        match rel.phase {
            Phase::Slip(k) => self.clean_slip_piece(rel, k, hr, (t, tb), acc),
            Phase::Flight => self.clean_flight_piece(rel, hr, (t, tb), acc),
            Phase::Stick => false,
        }
    }

    /// Slip in mode `k` without an event: `N ≥ 0` at the start and neither `N` nor (with a
    /// switch at `w = 0`) `s·w` can change sign on the piece.
    #[inline(always)]
    fn clean_slip_piece(
        &self,
        rel: &mut Rel,
        k: usize,
        hr: &HalfRoad,
        (t, tb): (f64, f64),
        acc: &mut Acc,
    ) -> bool {
        let car = &self.car;
        let md = &car.slip[k];
        let e = self.particular(k, hr);
        let xi = [rel.x - e.0 - e.1 * t, rel.w - e.1];
        let phi = if t == 0.0 && tb == car.half {
            md.phi
        } else {
            self.transition_over(k, tb - t, &mut acc.transitions)
        };
        let at_t = self.slip_at_start(k, xi, e, t);
        let at_tb = self.slip_from(k, &phi, xi, e, tb);
        let (na, nb) = (
            self.normal_jet(md.damping, md.friction, at_t),
            self.normal_jet(md.damping, md.friction, at_tb),
        );
        let dt = tb - t;
        // a bound of ‖ξ''‖∞ over the piece
        let xi2 = self.curvature[k] * xi[0].abs().max(xi[1].abs());
        let n2 = (car.stiffness.abs() + md.damping.abs()) * xi2;
        // (the bound first: it reads the values only, and clears most pieces)
        if na[0] < 0.0 || !(bounded_away(na[0], nb[0], n2, dt) || keeps_signs(na, nb, 2)) {
            return false;
        }
        if !car.smooth {
            let s = md.sign;
            let sw = |st: [f64; 4]| [s * st[1], s * st[2], s * st[3]];
            let (swa, swb) = (sw(at_t), sw(at_tb));
            if s * rel.w < 0.0
                || !(bounded_away(swa[0], swb[0], xi2, dt) || keeps_signs(swa, swb, 1))
            {
                return false;
            }
        }
        Self::finish_slip(rel, acc, &phi, at_tb, e, tb);
        true
    }

    /// Flight without a landing: `w` keeps its sign (with a switch at `w = 0`), the landing
    /// functions `x_free − x` and `N_g` keep theirs, and the end is below its landing surface
    /// (at the piece's midpoint, as the search tests it): the flight goes on, armed.
    #[inline(always)]
    fn clean_flight_piece(
        &self,
        rel: &mut Rel,
        hr: &HalfRoad,
        (t, tb): (f64, f64),
        acc: &mut Acc,
    ) -> bool {
        let start = (rel.x, rel.w);
        let at = |tau: f64| self.flight_at(hr, start, t, tau);
        let (at_t, at_tb) = (self.flight_start(hr, start, t), at(tb));
        let dt = tb - t;
        // The common flight piece: the road end clear of the road all along (`x_free − x < 0`
        // throughout, its second derivative `−ẇ` linear in τ), so `min(x_free − x, N_g) < 0`
        // whatever `N_g` and the sign of `w` do: the search finds no landing and arms the
        // flight (9 in 10 of fig7's flight pieces).
        let gap_curvature = at_t[2].abs().max(at_tb[2].abs());
        if stays_below(
            self.x_free - at_t[0],
            self.x_free - at_tb[0],
            gap_curvature,
            dt,
        ) {
            rel.armed = true;
            self.finish_flight(rel, acc, hr, (start, t), (at_tb, tb));
            return true;
        }
        let w_jet = |st: [f64; 4]| [st[1], st[2], st[3]];
        // (without a switch at w = 0 the sign of w does not matter)
        let w_clear = self.car.smooth
            || keeps_signs(w_jet(at_t), w_jet(at_tb), 1)
            || bounded_away(at_t[1], at_tb[1], at_t[3].abs(), dt);
        if !w_clear {
            return false;
        }
        let at_mid = at(0.5 * (t + tb));
        let (damping, friction) = self.glued_law(at_mid[1]);
        let delta = |st: [f64; 4]| self.landing_gap(st);
        let normal = |st: [f64; 4]| self.normal_jet(damping, friction, st);
        // second derivatives, linear in τ: their largest modulus is at an end
        let delta2 = at_t[2].abs().max(at_tb[2].abs());
        let normal2 = |st: [f64; 4]| (self.car.stiffness * st[2] + damping * st[3]).abs();
        let normal2 = normal2(at_t).max(normal2(at_tb));
        // Or `N_g` stays negative all along (one glued law: `w` keeps its sign): again no
        // landing whatever the gap does (the road end below its free length while the element
        // would pull).
        if stays_below(normal(at_t)[0], normal(at_tb)[0], normal2, dt) {
            rel.armed = true;
            self.finish_flight(rel, acc, hr, (start, t), (at_tb, tb));
            return true;
        }
        let clears = |g: &dyn Fn([f64; 4]) -> [f64; 3], bound: f64| {
            let (ga, gb) = (g(at_t), g(at_tb));
            keeps_signs(ga, gb, 2) || bounded_away(ga[0], gb[0], bound, dt)
        };
        if !clears(&delta, delta2)
            || !clears(&normal, normal2)
            || (delta(at_mid)[0] >= 0.0 && normal(at_mid)[0] >= 0.0)
        {
            return false;
        }
        rel.armed = true;
        self.finish_flight(rel, acc, hr, (start, t), (at_tb, tb));
        true
    }
}

/// `‖A²‖∞ e^{‖A‖∞ Δ}` for `A = [[0, 1], [−b, −a]]` (a slip mode's flow, `a` [1/s], `b`
/// [1/s²]) and a piece of length `Δ` [s]: times `‖ξ‖∞`, a bound of `‖A² e^{Aτ} ξ‖∞` (the
/// homogeneous part's second derivative) for every `τ ∈ [0, Δ]`, since `‖e^{Aτ}‖ ≤ e^{‖A‖τ}`.
pub(super) fn curvature(a: f64, b: f64, piece: f64) -> f64 {
    // A² = [[−b, −a], [a b, a² − b]]
    let norm_a = (b.abs() + a.abs()).max(1.0);
    let norm_a2 = (b.abs() + a.abs()).max((a * b).abs() + (a * a - b).abs());
    norm_a2 * (norm_a * piece).exp()
}

/// Whether a function with values `ga`, `gb` at the ends of an interval of length `dt` [s]
/// and a second derivative bounded by `curvature` in modulus there keeps its sign on it: it
/// departs from the chord between its ends by at most `curvature dt² / 8`, so it does where
/// both ends lie beyond twice that on the same side of zero (the factor 2 a margin for the
/// rounding of the ends).
#[inline(always)]
fn bounded_away(ga: f64, gb: f64, curvature: f64, dt: f64) -> bool {
    stays_below(-ga, -gb, curvature, dt) || stays_below(ga, gb, curvature, dt)
}

/// [`bounded_away`] below zero only: the function stays negative on the interval.
#[inline(always)]
fn stays_below(ga: f64, gb: f64, curvature: f64, dt: f64) -> bool {
    ga.max(gb) < -0.25 * curvature * dt * dt
}

#[cfg(test)]
mod tests {
    use super::super::super::linalg::{mat_vec, transition};
    use super::{bounded_away, curvature};

    #[test]
    fn the_curvature_bound_holds_for_the_slip_modes_flow() {
        // ‖A² e^{Aτ} ξ‖∞ against the bound, over τ ∈ [0, Δ], for under-, critically and
        // over-damped flows and pieces up to about a half period.
        for &(a, b) in &[
            (0.2, 1.0),
            (2.0, 1.0),
            (0.0, 4.0),
            (30.0, 50.0),
            (1e-3, 1e4),
        ] {
            for &piece in &[1e-3, 0.05, 0.5] {
                let bound = curvature(a, b, piece);
                for &xi in &[[1.0_f64, 0.0], [0.0, 1.0], [0.7, -0.4], [-3.0, 2.0]] {
                    let norm = f64::max(xi[0].abs(), xi[1].abs());
                    for i in 0..=100 {
                        let p = mat_vec(&transition(a, b, piece * i as f64 / 100.0), xi);
                        // ξ'' = A² ξ(τ)
                        let second = [-b * p[0] - a * p[1], a * b * p[0] + (a * a - b) * p[1]];
                        let got = f64::max(second[0].abs(), second[1].abs());
                        assert!(
                            got <= bound * norm * (1.0 + 1e-12),
                            "{a} {b} {piece} {xi:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn a_function_cleared_by_its_curvature_bound_keeps_its_sign() {
        // Cubics g(τ) = c0 + c1 τ + c2 τ² + c3 τ³ on [0, 1]: g'' = 2 c2 + 6 c3 τ is linear, so
        // its largest modulus is at an end (the bound the flight pieces use). Wherever the
        // screen clears g, g sampled finely never changes sign; and it clears a case with an
        // interior extremum that the end signs of g' alone would send to the search.
        let grid = [-3.0, -1.0, -0.3, 0.0, 0.3, 1.0, 3.0];
        let mut cleared_with_extremum = 0;
        for &c0 in &[-2.0, -0.5, 0.05, 0.5, 2.0] {
            for &c1 in &grid {
                for &c2 in &grid {
                    for &c3 in &grid {
                        let g = |t: f64| c0 + t * (c1 + t * (c2 + t * c3));
                        let dg = |t: f64| c1 + t * (2.0 * c2 + 3.0 * c3 * t);
                        let curvature = (2.0 * c2).abs().max((2.0 * c2 + 6.0 * c3).abs());
                        if !bounded_away(g(0.0), g(1.0), curvature, 1.0) {
                            continue;
                        }
                        let sign = g(0.0) > 0.0;
                        for i in 0..=1000 {
                            let t = i as f64 / 1000.0;
                            assert_eq!(g(t) > 0.0, sign, "{c0} {c1} {c2} {c3} at {t}");
                        }
                        if (dg(0.0) >= 0.0) != (dg(1.0) >= 0.0) {
                            cleared_with_extremum += 1;
                        }
                    }
                }
            }
        }
        assert!(cleared_with_extremum > 0);
    }
}
