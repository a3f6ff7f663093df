//! The bookkeeping every exact propagator's steady-lap iteration shares, defined once: the
//! settings' checks, the judgement of each lap's residual (met the tolerance, stalled at the
//! round-off floor, or go on), the error when no lap closed, and the 2×2 Newton estimate of the
//! lap map's fixed point. Each propagator keeps its own loop (what it probes, when it tries
//! Newton and what it does after a Newton step that made things worse).

use crate::VehicleError;
use crate::steady::{Convergence, LapLimit, ResidualHistory};

/// The state of a steady-lap iteration: the tolerance, the residuals so far, the last lap's
/// residual, round-off floor and event count.
#[derive(Debug, Clone)]
pub(crate) struct LapIteration {
    /// Relative residual tolerance [-].
    tol: f64,
    /// Laps allowed, and whether the search may end early.
    limit: LapLimit,
    /// The residuals so far.
    history: ResidualHistory,
    /// The last lap's residual [-] (∞ before the first).
    residual: f64,
    /// The last lap's round-off floor [-].
    floor: f64,
    /// Events of the last lap whose events were counted.
    events: usize,
}

impl LapIteration {
    /// An iteration to the relative tolerance `tol` within `limit` (at most `limit.max_laps`
    /// laps); errors where `tol` is not positive and finite or `max_laps` is 0.
    pub(crate) fn new(tol: f64, limit: impl Into<LapLimit>) -> Result<Self, VehicleError> {
        let limit = limit.into();
        if !(tol.is_finite() && tol > 0.0) {
            return Err(VehicleError::InvalidParameter {
                name: "tolerance",
                value: tol,
                requirement: "positive and finite",
            });
        }
        if limit.max_laps == 0 {
            return Err(VehicleError::InvalidParameter {
                name: "max_laps",
                value: 0.0,
                requirement: "at least 1",
            });
        }
        Ok(Self {
            tol,
            limit,
            history: ResidualHistory::new(),
            residual: f64::INFINITY,
            floor: 0.0,
            events: 0,
        })
    }

    /// Records a lap's `residual` and round-off `floor` (and its `events`, where counted) and
    /// says whether the iteration is done: the residual met the tolerance, or stalled at the
    /// floor (accepted, flagged); `None` to go on.
    pub(crate) fn judge(
        &mut self,
        residual: f64,
        floor: f64,
        events: Option<usize>,
    ) -> Option<Convergence> {
        self.residual = residual;
        self.history.push(residual);
        self.floor = floor;
        if let Some(events) = events {
            self.events = events;
        }
        if residual <= self.tol {
            Some(Convergence::Converged)
        } else if self.history.stalled_at_floor(floor) {
            Some(Convergence::Stalled {
                residual,
                floor,
                tolerance: self.tol,
            })
        } else {
            None
        }
    }

    /// The laps the search may drive [-].
    pub(crate) fn max_laps(&self) -> usize {
        self.limit.max_laps
    }

    /// True when the search should end now without a periodic lap although laps are left:
    /// under a limit that may give up early, the residuals so far show it will not converge
    /// within them ([`ResidualHistory::gives_up`]). Checked after a lap [`Self::judge`] did not
    /// accept.
    pub(crate) fn gives_up(&self) -> bool {
        self.history.gives_up(self.limit, self.tol, self.floor)
    }

    /// The error after the laps driven without one that closed (all `max_laps`, or fewer where
    /// the search gave up early): the laps, the last residual, the diagnosis of the residuals
    /// and the last ones, the last counted events.
    pub(crate) fn not_periodic(&self) -> VehicleError {
        VehicleError::NotPeriodic {
            laps: self.history.laps(),
            residual: self.residual,
            tolerance: self.tol,
            diagnosis: Box::new(self.history.diagnose(self.tol)),
            history: self.history.recent(),
            events: self.events,
        }
    }
}

/// The Newton estimate `z + (I − J)⁻¹ (P(z) − z)` of a 2-state lap map's fixed point from the
/// lap's Jacobian `j`, its start `z = (y, ẏ)` and its end `P(z)` [m, m/s]; `None` where `I − J`
/// is singular to round-off or the estimate is not finite.
pub(crate) fn newton_2x2(
    j: [[f64; 2]; 2],
    (y0, v0): (f64, f64),
    (y1, v1): (f64, f64),
) -> Option<(f64, f64)> {
    let (a, b, c, d) = (1.0 - j[0][0], -j[0][1], -j[1][0], 1.0 - j[1][1]);
    let det = a * d - b * c;
    if !(det.is_finite() && det.abs() > 1e-14 * (a.abs() + b.abs()) * (c.abs() + d.abs())) {
        return None;
    }
    let (r0, r1) = (y1 - y0, v1 - v0);
    let y = y0 + (d * r0 - b * r1) / det;
    let ydot = v0 + (-c * r0 + a * r1) / det;
    (y.is_finite() && ydot.is_finite()).then_some((y, ydot))
}

#[cfg(test)]
mod tests {
    use super::{LapIteration, newton_2x2};
    use crate::steady::Convergence;

    #[test]
    fn newton_finds_the_fixed_point_of_an_affine_map() {
        // P(z) = J z + c has the fixed point z* = (I − J)⁻¹ c; from any z one step lands on it.
        let j = [[0.5, 0.2], [-0.1, 0.3]];
        let c = [1.0, -2.0];
        let p = |z: (f64, f64)| {
            (
                j[0][0] * z.0 + j[0][1] * z.1 + c[0],
                j[1][0] * z.0 + j[1][1] * z.1 + c[1],
            )
        };
        // (I − J) = [[0.5, −0.2], [0.1, 0.7]], det 0.37
        let star = (
            (0.7 * c[0] + 0.2 * c[1]) / 0.37,
            (-0.1 * c[0] + 0.5 * c[1]) / 0.37,
        );
        let z = (3.0, 4.0);
        let (y, v) = newton_2x2(j, z, p(z)).unwrap();
        assert!((y - star.0).abs() < 1e-14 && (v - star.1).abs() < 1e-14);
        // I − J singular (J = I): no estimate
        assert!(newton_2x2([[1.0, 0.0], [0.0, 1.0]], z, p(z)).is_none());
    }

    #[test]
    fn the_iteration_stops_at_the_tolerance_and_reports_the_last_lap() {
        assert!(LapIteration::new(0.0, 3).is_err());
        assert!(LapIteration::new(1e-9, 0).is_err());
        let mut it = LapIteration::new(1e-9, 3).unwrap();
        assert_eq!(it.judge(1e-3, 0.0, Some(7)), None);
        assert_eq!(it.judge(1e-6, 0.0, None), None);
        match it.not_periodic() {
            crate::VehicleError::NotPeriodic {
                laps,
                residual,
                events,
                ..
            } => assert_eq!((laps, residual, events), (2, 1e-6, 7)),
            e => panic!("{e:?}"),
        }
        assert_eq!(it.judge(1e-10, 0.0, None), Some(Convergence::Converged));
    }

    #[test]
    fn an_iteration_that_may_give_up_ends_where_the_rule_says_and_reports_its_laps() {
        use crate::steady::LapLimit;
        // Falling at 0.984 per lap from 1e-2: reaching 1e-10 needs ln(1e-8)/ln(0.984) ≈ 1 142
        // laps, more than the 500 allowed. With the early end the search stops once it has the
        // full window of 8 residuals; without it, it goes on.
        let limit = LapLimit {
            max_laps: 500,
            give_up_early: true,
        };
        let mut early = LapIteration::new(1e-10, limit).unwrap();
        let mut plain = LapIteration::new(1e-10, 500).unwrap();
        for k in 0..8 {
            let r = 1e-2 * 0.984f64.powi(k);
            assert_eq!(early.judge(r, 1e-16, Some(4)), None);
            assert_eq!(plain.judge(r, 1e-16, Some(4)), None);
            assert_eq!(early.gives_up(), k == 7, "lap {k}");
            assert!(!plain.gives_up());
        }
        match early.not_periodic() {
            crate::VehicleError::NotPeriodic { laps, .. } => assert_eq!(laps, 8),
            e => panic!("{e:?}"),
        }
        // The same fall with 2 000 laps allowed reaches the tolerance in time: no early end.
        let roomy = LapLimit {
            max_laps: 2000,
            ..limit
        };
        let mut it = LapIteration::new(1e-10, roomy).unwrap();
        for k in 0..8 {
            it.judge(1e-2 * 0.984f64.powi(k), 1e-16, None);
        }
        assert!(!it.gives_up());
        // A residual near its round-off floor is left to the stall test.
        let mut it = LapIteration::new(1e-12, limit).unwrap();
        for k in 0..8 {
            it.judge(3e-12 * 0.9999f64.powi(k), 1e-12, None);
        }
        assert!(!it.gives_up());
    }
}
