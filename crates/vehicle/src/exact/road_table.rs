//! The road's share of a lap, made once per steady-lap search: what every half step's closed
//! form reads from the road alone (the particular solution's `e₁` and both slip modes' `e₀`, the
//! road's `u̇` at the half step's start) and what the knots carry, so that the laps of one
//! search (the same road and car) do not compute them again (the same values, bit for bit: the
//! same functions as the half steps: [`ExactQuarterCar::half_road`] and
//! [`ExactQuarterCar::particular`]).

use super::{ExactQuarterCar, RoadView};

/// One knot interval's road terms.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct KnotTerms {
    /// `u_end(i − 1) − u_i` [m]: the carry of the relative displacement into this interval
    /// (0 for interval 0).
    pub(super) carry_x: f64,
    /// `u̇_end(i − 1) − v b_i` [m/s]: the carry of the relative velocity (0 for interval 0).
    pub(super) carry_w: f64,
    /// `u̇` at the interval's midpoint [m/s].
    pub(super) ud_mid: f64,
    /// Per half step: `e₁` [m/s], `e₀` of slip modes 0 and 1 [m], `u̇` at its start [m/s].
    pub(super) halves: [[f64; 4]; 2],
}

/// The road terms of every knot interval of a lap, with the road's largest knot height and the
/// road's state at the lap end.
#[derive(Debug, Clone, Default)]
pub(super) struct RoadTable {
    pub(super) knots: Vec<KnotTerms>,
    /// `max |u_i|` over the knots [m] (the lap's `scales.u`).
    pub(super) scale_u: f64,
    /// `u` and `u̇` at the end of the last interval [m, m/s].
    pub(super) end: (f64, f64),
}

impl RoadTable {
    /// The terms of `road` for `car`, into this table's storage (no allocation once it has
    /// held as many intervals).
    pub(super) fn fill(&mut self, car: &ExactQuarterCar, road: RoadView<'_>) {
        let coeffs = road.coefficients();
        let (v, dx) = (car.speed, car.spacing);
        // u and u̇ at the end of interval c.
        let end = |c: &[f64; 4]| {
            (
                c[0] + dx * (c[1] + dx * (c[2] + dx * c[3])),
                v * (c[1] + dx * (2.0 * c[2] + 3.0 * dx * c[3])),
            )
        };
        self.knots.resize(coeffs.len(), KnotTerms::default());
        let mut scale_u = 0.0f64;
        for (i, (c, terms)) in coeffs.iter().zip(self.knots.iter_mut()).enumerate() {
            let (carry_x, carry_w) = if i > 0 {
                let (u_end, ud_end) = end(&coeffs[i - 1]);
                (u_end - c[0], ud_end - v * c[1])
            } else {
                (0.0, 0.0)
            };
            scale_u = scale_u.max(c[0].abs());
            let half = |h: usize| {
                let s0 = 0.5 * dx * h as f64;
                let hr = car.half_road(c, s0, 0.0, 0.0);
                let (e0_pos, e1) = car.particular(&car.slip[0], &hr);
                let (e0_neg, _) = car.particular(&car.slip[1], &hr);
                [e1, e0_pos, e0_neg, hr.ud0]
            };
            *terms = KnotTerms {
                carry_x,
                carry_w,
                ud_mid: v * (c[1] + dx * (c[2] + 0.75 * dx * c[3])),
                halves: [half(0), half(1)],
            };
        }
        self.scale_u = scale_u;
        self.end = coeffs.last().map_or((0.0, 0.0), end);
    }
}
