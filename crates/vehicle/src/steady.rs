//! Telling a converged periodic steady state from one whose residual stalled at its round-off
//! floor, and from one that does not converge (shared by the exact and the general path).
//!
//! A steady-state search drives laps (periods) until the lap-start state repeats to a relative
//! tolerance. The computed lap map `P` is the true map plus rounding noise of some size `σ`
//! (the floor): once `|P(z) − z|` is down to `σ`, further laps only hop between states `σ`
//! apart (often a 2-cycle), and a tolerance below `σ` is never met. The floor is estimated by
//! each path from the magnitudes its arithmetic handles (see their `floor` docs); a search
//! whose residual has stopped decreasing ([`STALL_LAPS`] laps without halving) within
//! [`FLOOR_FACTOR`] × floor is accepted as [`Convergence::Stalled`], which the caller records as
//! a warning. Anything else that does not meet the tolerance is an error that says what its
//! last residuals did ([`crate::residual_trend::classify_residuals`]), with the residuals.

use crate::residual_trend::{ResidualTrend, classify_residuals};

/// Laps without the residual halving after which it counts as stalled.
pub const STALL_LAPS: usize = 5;

/// A stalled residual is accepted up to this multiple of the estimated round-off floor. The
/// estimates bound each step's rounding by `ε` × the moduli of the terms it adds (root-sum-
/// square over the steps), which is above the noise actually seen (7× in the case of issue 8:
/// floor 2.5e-9, residual stuck in a 2-cycle at 3.4e-10); 10 leaves room for an unlucky
/// walk, while a lap that truly does not close stays orders of magnitude above.
pub const FLOOR_FACTOR: f64 = 10.0;

/// How many of the last residuals an error reports.
pub const HISTORY_REPORTED: usize = 8;

/// How a steady-state search ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Convergence {
    /// The residual met the requested tolerance.
    Converged,
    /// The residual stopped decreasing at its round-off floor, above the requested tolerance;
    /// the lap is as periodic as the arithmetic can make it and was accepted.
    Stalled {
        /// The accepted residual [-].
        residual: f64,
        /// The estimated round-off floor of the residual [-].
        floor: f64,
        /// The requested tolerance [-].
        tolerance: f64,
    },
}

impl Convergence {
    /// The warning a caller records for a stalled search, `None` when converged.
    pub fn warning(&self) -> Option<String> {
        match *self {
            Convergence::Converged => None,
            Convergence::Stalled {
                residual,
                floor,
                tolerance,
            } => Some(format!(
                "the periodicity residual stalled at {residual:.3e} above solver.steady_tol = {tolerance:e}, at its round-off floor (estimated {floor:.3e}): accepted as periodic"
            )),
        }
    }
}

/// How many laps a steady-state search may drive, and whether it ends as soon as its residuals
/// show that it will not converge within the laps left ([`crate::residual_trend::will_not_converge`];
/// the caller has a fallback: the transient passage of `solver.passage = "auto"`). A plain
/// lap count converts into a limit without the early end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LapLimit {
    /// Laps driven at most [-] (at least 1).
    pub max_laps: usize,
    /// End the search early once it cannot converge within `max_laps` (see the type).
    pub give_up_early: bool,
}

impl From<usize> for LapLimit {
    /// `max_laps` laps, all of them driven before the search fails.
    fn from(max_laps: usize) -> Self {
        Self {
            max_laps,
            give_up_early: false,
        }
    }
}

/// Residuals a [`ResidualHistory`] keeps: enough for [`HISTORY_REPORTED`] and for the
/// [`STALL_LAPS`] + 1 of the stall test.
const WINDOW: usize = if HISTORY_REPORTED > STALL_LAPS + 1 {
    HISTORY_REPORTED
} else {
    STALL_LAPS + 1
};

/// The residuals of a steady-state search, one per lap: the last few kept in a fixed window
/// (no allocation per search or lap), the earlier ones by their minimum.
#[derive(Debug, Clone, PartialEq)]
pub struct ResidualHistory {
    /// The last `min(laps, WINDOW)` residuals, lap `k` at `k % WINDOW`.
    window: [f64; WINDOW],
    /// Laps recorded.
    laps: usize,
    /// Minimum of the residuals before the last [`STALL_LAPS`] (∞ while there are none).
    before_min: f64,
    /// Minimum of the residuals that left the window (∞ while there are none).
    left_window_min: f64,
}

impl Default for ResidualHistory {
    fn default() -> Self {
        Self {
            window: [0.0; WINDOW],
            laps: 0,
            before_min: f64::INFINITY,
            left_window_min: f64::INFINITY,
        }
    }
}

impl ResidualHistory {
    /// An empty history.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records the residual of one more lap.
    pub fn push(&mut self, residual: f64) {
        let slot = &mut self.window[self.laps % WINDOW];
        if self.laps >= WINDOW {
            // lap `laps − WINDOW` leaves the window
            self.left_window_min = self.left_window_min.min(*slot);
        }
        *slot = residual;
        self.laps += 1;
        // The lap that just left the last STALL_LAPS (still in the window: WINDOW > STALL_LAPS).
        if self.laps > STALL_LAPS {
            let left = self.get(self.laps - 1 - STALL_LAPS);
            self.before_min = self.before_min.min(left);
        }
    }

    /// Residual of lap `k` (0-based), one of the last `WINDOW`.
    fn get(&self, k: usize) -> f64 {
        debug_assert!(k < self.laps && k + WINDOW >= self.laps);
        self.window[k % WINDOW]
    }

    /// The last `count` residuals (at most those kept), oldest first.
    fn last(&self, count: usize) -> impl Iterator<Item = f64> + '_ {
        let count = count.min(self.laps).min(WINDOW);
        (self.laps - count..self.laps).map(|k| self.get(k))
    }

    /// Laps recorded [-].
    pub fn laps(&self) -> usize {
        self.laps
    }

    /// True when a search under `limit` should end now: it may give up early, its last
    /// residual is above [`FLOOR_FACTOR`] × `floor` (a residual near its round-off floor is
    /// left to the stall test) and [`crate::residual_trend::will_not_converge`] says the last
    /// residuals cannot reach `tolerance` within the laps left. Allocation-free.
    pub fn gives_up(&self, limit: LapLimit, tolerance: f64, floor: f64) -> bool {
        use crate::residual_trend::{CLASSIFIED_LAPS, will_not_converge};
        // the window holds the residuals the rule fits
        const _: () = assert!(WINDOW >= CLASSIFIED_LAPS);
        if !limit.give_up_early || self.laps < CLASSIFIED_LAPS {
            return false;
        }
        let mut recent = [0.0; CLASSIFIED_LAPS];
        for (slot, r) in recent.iter_mut().zip(self.last(CLASSIFIED_LAPS)) {
            *slot = r;
        }
        let last = recent[CLASSIFIED_LAPS - 1];
        // the smallest residual before the fitted ones: those that left the window, and the
        // window's older than the last CLASSIFIED_LAPS (none while the two are equal)
        let best_before = self
            .last(WINDOW)
            .take(WINDOW.min(self.laps) - CLASSIFIED_LAPS)
            .fold(self.left_window_min, f64::min);
        let laps_left = limit.max_laps.saturating_sub(self.laps);
        last > FLOOR_FACTOR * floor && will_not_converge(&recent, best_before, tolerance, laps_left)
    }

    /// The last [`HISTORY_REPORTED`] residuals, oldest first.
    pub fn recent(&self) -> Vec<f64> {
        self.last(HISTORY_REPORTED).collect()
    }

    /// True when the last [`STALL_LAPS`] residuals did not fall below half the smallest one
    /// before them (no progress), with at least one earlier lap to compare with.
    pub fn no_progress(&self) -> bool {
        if self.laps <= STALL_LAPS {
            return false;
        }
        let recent = self.last(STALL_LAPS).fold(f64::INFINITY, f64::min);
        recent >= 0.5 * self.before_min
    }

    /// True when the search has stalled at its round-off floor `floor`: no progress over
    /// [`STALL_LAPS`] laps and the last residual within [`FLOOR_FACTOR`] × `floor`.
    pub fn stalled_at_floor(&self, floor: f64) -> bool {
        self.no_progress()
            && self
                .last(1)
                .next()
                .is_some_and(|r| r <= FLOOR_FACTOR * floor)
    }

    /// What the last [`HISTORY_REPORTED`] residuals did, for a search that did not reach
    /// `tolerance` ([`classify_residuals`]: the one reading of them, which the early give-up
    /// rule uses too).
    pub fn diagnose(&self, tolerance: f64) -> ResidualTrend {
        classify_residuals(&self.recent(), tolerance)
    }
}

/// The last residuals as a short list for error messages.
pub(crate) fn format_history(history: &[f64]) -> String {
    let items: Vec<String> = history.iter().map(|r| format!("{r:.2e}")).collect();
    format!("[{}]", items.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn history(r: &[f64]) -> ResidualHistory {
        let mut h = ResidualHistory::new();
        for &x in r {
            h.push(x);
        }
        h
    }

    #[test]
    fn the_fixed_window_answers_as_the_whole_history_would() {
        // Residuals that fall, stall and jump (a seeded LCG: deterministic, no dependency).
        let mut state = 12345u64;
        let mut all = Vec::new();
        let mut h = ResidualHistory::new();
        for lap in 0..60 {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let noise = (state >> 11) as f64 / (1u64 << 53) as f64;
            let r = if lap < 20 {
                0.7f64.powi(lap)
            } else {
                1e-6 * (0.5 + noise)
            };
            all.push(r);
            h.push(r);
            let n = all.len();
            // The definitions on the whole list (what the window replaces).
            let expected_no_progress = n > STALL_LAPS && {
                let before = all[..n - STALL_LAPS]
                    .iter()
                    .copied()
                    .fold(f64::INFINITY, f64::min);
                let recent = all[n - STALL_LAPS..]
                    .iter()
                    .copied()
                    .fold(f64::INFINITY, f64::min);
                recent >= 0.5 * before
            };
            assert_eq!(h.no_progress(), expected_no_progress, "lap {lap}");
            assert_eq!(
                h.recent(),
                all[n.saturating_sub(HISTORY_REPORTED)..].to_vec()
            );
            assert_eq!(
                h.stalled_at_floor(2e-7),
                expected_no_progress && r <= FLOOR_FACTOR * 2e-7
            );
        }
    }

    #[test]
    fn the_error_of_a_search_that_did_not_close_says_what_its_residuals_did() {
        let error = |residuals: &[f64]| {
            let h = history(residuals);
            crate::VehicleError::NotPeriodic {
                laps: h.laps(),
                residual: residuals[residuals.len() - 1],
                tolerance: 1e-10,
                diagnosis: Box::new(h.diagnose(1e-10)),
                history: h.recent(),
                events: 12,
            }
            .to_string()
        };
        let flat = error(&[
            1.1e-2, 0.93e-2, 1.05e-2, 1.02e-2, 0.9e-2, 1.08e-2, 1.07e-2, 0.95e-2,
        ]);
        assert!(flat.starts_with("no periodic state after 8 laps"), "{flat}");
        assert!(flat.contains("no trend"), "{flat}");
        assert!(!flat.contains("more laps needed"), "{flat}");
        let falling: Vec<f64> = (0..8).map(|k| 1e-3 * 0.984f64.powi(k)).collect();
        let falling = error(&falling);
        assert!(falling.contains("falling by a factor 0.984"), "{falling}");
        assert!(falling.contains("more laps needed"), "{falling}");
        // a 3-cycle of the lap map (the residuals repeat): no "more laps needed"
        let cycle: Vec<f64> = (0..8).map(|k| [0.245, 0.646, 0.886][k % 3]).collect();
        let cycle = error(&cycle);
        assert!(cycle.contains("repeating every 3 laps"), "{cycle}");
        assert!(!cycle.contains("more laps needed"), "{cycle}");
    }

    #[test]
    fn geometric_decrease_is_progress_and_a_plateau_is_not() {
        let falling: Vec<f64> = (0..10).map(|k| 0.5f64.powi(k)).collect();
        assert!(!history(&falling).no_progress());
        // the last 8 residuals, 0.5^2 … 0.5^9
        match history(&falling).diagnose(1e-6) {
            ResidualTrend::Falling {
                rate, laps_needed, ..
            } => {
                assert!((rate - 0.5).abs() < 1e-12);
                // from 0.5^9 to 1e-6 at a factor 2 per lap: log2(0.5^9 / 1e-6) ≈ 10.9
                assert!((laps_needed - (0.5f64.powi(9) / 1e-6).log2()).abs() < 1e-9);
            }
            other => panic!("{other:?}"),
        }
        let plateau = [
            1e-3, 1e-6, 1e-9, 3e-10, 3.4e-10, 3.3e-10, 3.4e-10, 3.3e-10, 3.4e-10,
        ];
        let h = history(&plateau);
        assert!(h.no_progress());
        assert!(h.stalled_at_floor(1e-10));
        assert!(!h.stalled_at_floor(1e-12));
        // the last 8: a fall, then a plateau that alternates by 3 %
        assert!(!matches!(
            h.diagnose(1e-10),
            ResidualTrend::Falling { .. } | ResidualTrend::TooFew
        ));
    }
}
