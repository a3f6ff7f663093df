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
        if na[0] < 0.0 || !(keeps_signs(na, nb, 2) || bounded_away(na[0], nb[0], n2, dt)) {
            return false;
        }
        if !car.smooth {
            let s = md.sign;
            let sw = |st: [f64; 4]| [s * st[1], s * st[2], s * st[3]];
            let (swa, swb) = (sw(at_t), sw(at_tb));
            if s * rel.w < 0.0
                || !(keeps_signs(swa, swb, 1) || bounded_away(swa[0], swb[0], xi2, dt))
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
        let (at_t, at_tb) = (at(t), at(tb));
        let dt = tb - t;
        let w_jet = |st: [f64; 4]| [st[1], st[2], st[3]];
        // (without a switch at w = 0 the sign of w does not matter)
        let w_clear = self.car.smooth
            || keeps_signs(w_jet(at_t), w_jet(at_tb), 1)
            || bounded_away(at_t[1], at_tb[1], at_t[3].abs(), dt);
        if !w_clear {
            return false;
        }
        let at_mid = at(0.5 * (t + tb));
        let sigma = if at_mid[1] == 0.0 {
            0.0
        } else {
            at_mid[1].signum()
        };
        let (damping, friction) = (self.glued_damping(sigma), sigma * self.car.friction);
        let delta = |st: [f64; 4]| [self.x_free - st[0], -st[1], -st[2]];
        let normal = |st: [f64; 4]| self.normal_jet(damping, friction, st);
        // second derivatives, linear in τ: their largest modulus is at an end
        let delta2 = at_t[2].abs().max(at_tb[2].abs());
        let normal2 = |st: [f64; 4]| (self.car.stiffness * st[2] + damping * st[3]).abs();
        let normal2 = normal2(at_t).max(normal2(at_tb));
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

/// Whether a function with values `ga`, `gb` at the ends of an interval of length `dt` [s]
/// and a second derivative bounded by `curvature` in modulus there keeps its sign on it: it
/// departs from the chord between its ends by at most `curvature dt² / 8`, so it does where
/// both ends lie beyond twice that on the same side of zero (the factor 2 a margin for the
/// rounding of the ends).
#[inline(always)]
fn bounded_away(ga: f64, gb: f64, curvature: f64, dt: f64) -> bool {
    let margin = 0.25 * curvature * dt * dt;
    ga.min(gb) > margin || ga.max(gb) < -margin
}
