//! What the residuals of a steady-state search did: falling geometrically (and how many
//! more laps that needs), growing, oscillating between two levels, or no trend
//! ([`classify_residuals`]); and the rule by which a search gives up early
//! ([`will_not_converge`]).
//!
//! **Criterion.** Over the last `m` usable residuals `r_k` (the trailing run of positive, finite
//! values, at most [`CLASSIFIED_LAPS`]; at least 3), `ln r_k` is fitted by least squares with
//! `a + b k` and, from 5 residuals on, a period-2 term `+ c (−1)^k` (so an alternation neither
//! hides nor fakes a trend). With the standard errors `σ_b`, `σ_c` of the fit and `t` the
//! two-sided 95 % Student quantile of its degrees of freedom ([`student_t95`]):
//! - **falling** when `b + t σ_b < 0`: the rate per lap is `q = e^b`, and reaching the
//!   tolerance from the last residual needs `ln(tol / r_m) / ln q` more laps;
//! - **growing** when `b − t σ_b > 0`;
//! - otherwise **oscillating** when the period-2 term is significant, `|c| − t σ_c > 0` (the
//!   residual hops between two levels a factor `e^{2|c|}` apart: a 2-cycle of the lap map);
//! - otherwise **no trend**.
//!
//! Before the fit, a window whose residuals **repeat** with a period `p` of 2 to
//! [`MAX_CYCLE_PERIOD`] laps (`|ln r_k − ln r_{k−p}| ≤` [`CYCLE_LOG_TOLERANCE`] over at least
//! two periods) is **oscillating** with that period: the lap map has a `p`-cycle, whose
//! residuals the straight-line fit would read as a trend wherever the window ends inside a
//! cycle (a 3-cycle read as "falling by 0.964 per lap", 625 more laps).
//! (Seen on a lumped car flying over a two-harmonic road.)
//!
//! The fit's residual standard deviation is floored at [`LOG_NOISE_FLOOR`] (in `ln r`), so an
//! exact synthetic sequence (a zero-residual fit) does not turn a rounding-size slope into a
//! "significant" trend.

use std::fmt;

/// The most trailing residuals the classification fits (the vehicle crate reports 8).
pub const CLASSIFIED_LAPS: usize = 8;

/// Floor of the fit's residual standard deviation in `ln r` [-]: a relative wobble of 1e-9 of
/// a residual is far below anything a lap map shows, and keeps a noise-free fit's standard
/// errors above rounding.
pub const LOG_NOISE_FLOOR: f64 = 1e-9;

/// The longest period of a cycle of residuals that [`classify_residuals`] recognises [laps]
/// (two periods must fit in its window of [`CLASSIFIED_LAPS`]).
pub const MAX_CYCLE_PERIOD: usize = 4;

/// How closely residuals one period apart must agree for a cycle, in `ln r` [-]: a lap map's
/// cycle repeats its residuals to rounding (1e-12 seen), while a search falling or growing at
/// a rate `q` per lap changes them by `p |ln q|`, which stays above 1e-6 unless `q` is within
/// 3e-7 of 1 (a search that would need millions of laps either way).
pub const CYCLE_LOG_TOLERANCE: f64 = 1e-6;

/// What the last residuals of a steady-state search did (see the module's criterion).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ResidualTrend {
    /// Falling geometrically: more laps would reach the tolerance.
    Falling {
        /// Factor per lap `q = e^b` [-] (< 1).
        rate: f64,
        /// Standard error of `ln q` [-].
        log_rate_error: f64,
        /// Laps needed at that rate from the last residual to the tolerance (≥ 1).
        laps_needed: f64,
        /// Residuals fitted.
        laps: usize,
    },
    /// Growing geometrically.
    Growing {
        /// Factor per lap `q = e^b` [-] (> 1).
        rate: f64,
        /// Standard error of `ln q` [-].
        log_rate_error: f64,
        /// Residuals fitted.
        laps: usize,
    },
    /// No significant trend, alternating between two levels, or repeating with a period.
    Oscillating {
        /// Ratio of the largest to the smallest level [-] (> 1): `e^{2|c|}` of the fit for
        /// an alternation, over one period for a cycle.
        ratio: f64,
        /// The period [laps] (2 for an alternation).
        period: usize,
        /// Residuals fitted.
        laps: usize,
    },
    /// Neither a significant trend nor a significant alternation.
    NoTrend {
        /// Fitted factor per lap `e^b` [-] (not distinguishable from 1).
        rate: f64,
        /// Standard error of `ln q` [-].
        log_rate_error: f64,
        /// Residuals fitted.
        laps: usize,
    },
    /// Fewer than 3 usable (positive, finite) trailing residuals.
    TooFew,
}

/// The two-sided 95 % quantile of Student's t with `dof` degrees of freedom (exact table to
/// 10; above, `1.96 + 2.4/dof`, within 1 % of the quantile).
pub fn student_t95(dof: usize) -> f64 {
    const TABLE: [f64; 10] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
    ];
    match dof {
        0 => f64::INFINITY,
        1..=10 => TABLE[dof - 1],
        _ => 1.96 + 2.4 / dof as f64,
    }
}

/// Classifies the last residuals `history` (oldest first) of a search aiming at `tolerance`
/// (see the module's criterion).
pub fn classify_residuals(history: &[f64], tolerance: f64) -> ResidualTrend {
    let usable = history
        .iter()
        .rev()
        .take_while(|r| r.is_finite() && **r > 0.0)
        .count()
        .min(CLASSIFIED_LAPS);
    if usable < 3 {
        return ResidualTrend::TooFew;
    }
    let recent = &history[history.len() - usable..];
    // (on the stack: the searches classify after every lap, allocation-free)
    let mut logs = [0.0; CLASSIFIED_LAPS];
    for (l, r) in logs.iter_mut().zip(recent) {
        *l = r.ln();
    }
    let logs = &logs[..usable];
    if let Some(period) = cycle_period(logs) {
        let cycle = &recent[usable - period..];
        let (lo, hi) = cycle.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), &r| {
            (lo.min(r), hi.max(r))
        });
        return ResidualTrend::Oscillating {
            ratio: hi / lo,
            period,
            laps: usable,
        };
    }
    let fit = LogFit::new(logs);
    let t = student_t95(fit.dof);
    let (b, sb) = (fit.slope, fit.slope_error);
    let laps = usable;
    if b + t * sb < 0.0 {
        let last = recent[usable - 1];
        let laps_needed = ((tolerance / last).ln() / b).max(1.0);
        ResidualTrend::Falling {
            rate: b.exp(),
            log_rate_error: sb,
            laps_needed,
            laps,
        }
    } else if b - t * sb > 0.0 {
        ResidualTrend::Growing {
            rate: b.exp(),
            log_rate_error: sb,
            laps,
        }
    } else if fit.alternation.abs() - t * fit.alternation_error > 0.0 {
        ResidualTrend::Oscillating {
            ratio: (2.0 * fit.alternation.abs()).exp(),
            period: 2,
            laps,
        }
    } else {
        ResidualTrend::NoTrend {
            rate: b.exp(),
            log_rate_error: sb,
            laps,
        }
    }
}

/// The shortest period `p` (2 to [`MAX_CYCLE_PERIOD`]) with which the log residuals `logs`
/// repeat to [`CYCLE_LOG_TOLERANCE`] over at least two periods, where they are not all equal
/// (a constant residual is left to the fit: no trend).
fn cycle_period(logs: &[f64]) -> Option<usize> {
    let repeats = |p: usize| {
        logs.len() >= 2 * p
            && logs
                .iter()
                .zip(&logs[p..])
                .all(|(a, b)| (a - b).abs() <= CYCLE_LOG_TOLERANCE)
    };
    if repeats(1) {
        return None;
    }
    (2..=MAX_CYCLE_PERIOD).find(|&p| repeats(p))
}

/// The factor by which the residuals of the fitted window must undercut every earlier one of
/// their search to count as progress in [`will_not_converge`] [-].
pub const NEW_LOW_FACTOR: f64 = 0.5;

/// The early give-up rule of a steady-state search that has somewhere else to go (under
/// `solver.passage = "auto"` the transient passage): true when the last [`CLASSIFIED_LAPS`]
/// residuals `recent` (oldest first; all positive and finite) say the search will not reach
/// `tolerance` within the `laps_left` laps it may still drive:
/// - they fall at a rate `q` whose predicted laps to the tolerance (`ln(tol / r_last) / ln q`)
///   exceed `laps_left`; or
/// - they are growing, oscillating or have no trend, and made no progress: none of them is
///   below [`NEW_LOW_FACTOR`] × `best_before`, the smallest residual of the search before
///   them (∞ where there is none: such a verdict needs more laps than the window). A search
///   whose Newton steps hop between flight patterns for a few laps before they close reads as
///   "no trend" over the window; seen on fig7 at 1 000 vehicles converging after up to 16
///   laps, always below its earlier best within the next window.
///
/// False with fewer residuals (the fit is judged on a full window only). The verdict reads
/// nothing but the search's own residuals, so it is the same on any thread and after a resume.
pub fn will_not_converge(
    recent: &[f64],
    best_before: f64,
    tolerance: f64,
    laps_left: usize,
) -> bool {
    if recent.len() < CLASSIFIED_LAPS {
        return false;
    }
    let best = recent.iter().copied().fold(f64::INFINITY, f64::min);
    let progress = best < NEW_LOW_FACTOR * best_before;
    match classify_residuals(recent, tolerance) {
        ResidualTrend::Falling {
            laps_needed, laps, ..
        } => laps == CLASSIFIED_LAPS && laps_needed > laps_left as f64,
        ResidualTrend::Growing { laps, .. }
        | ResidualTrend::Oscillating { laps, .. }
        | ResidualTrend::NoTrend { laps, .. } => laps == CLASSIFIED_LAPS && !progress,
        ResidualTrend::TooFew => false,
    }
}

/// The least-squares fit `l_k ≈ a + b k (+ c (−1)^k from 5 points on)` with standard errors.
#[derive(Debug, Clone, Copy)]
struct LogFit {
    slope: f64,
    slope_error: f64,
    /// `c` (0 without the term).
    alternation: f64,
    /// Standard error of `c` (∞ without the term).
    alternation_error: f64,
    dof: usize,
}

impl LogFit {
    /// Fits `logs` (at least 3 values).
    fn new(logs: &[f64]) -> Self {
        let n = logs.len();
        let p = if n >= 5 { 3 } else { 2 };
        let basis = |k: usize| -> [f64; 3] {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            [1.0, k as f64, sign]
        };
        // normal equations X^T X β = X^T l (p ≤ 3)
        let mut xtx = [[0.0; 3]; 3];
        let mut xtl = [0.0; 3];
        for (k, l) in logs.iter().enumerate() {
            let x = basis(k);
            for i in 0..p {
                xtl[i] += x[i] * l;
                for j in 0..p {
                    xtx[i][j] += x[i] * x[j];
                }
            }
        }
        let inv = invert(&xtx, p);
        let mut beta = [0.0; 3];
        for (i, b) in beta.iter_mut().enumerate().take(p) {
            *b = (0..p).map(|j| inv[i][j] * xtl[j]).sum();
        }
        let sse: f64 = logs
            .iter()
            .enumerate()
            .map(|(k, l)| {
                let x = basis(k);
                let fitted: f64 = (0..p).map(|i| x[i] * beta[i]).sum();
                (l - fitted).powi(2)
            })
            .sum();
        let dof = n - p;
        let s = (sse / dof as f64).sqrt().max(LOG_NOISE_FLOOR);
        let (alternation, alternation_error) = if p == 3 {
            (beta[2], s * inv[2][2].sqrt())
        } else {
            (0.0, f64::INFINITY)
        };
        Self {
            slope: beta[1],
            slope_error: s * inv[1][1].sqrt(),
            alternation,
            alternation_error,
            dof,
        }
    }
}

/// The inverse of the leading `p × p` block of `m` (Gauss–Jordan with partial pivoting; the
/// normal matrices here are well conditioned: distinct k and an alternating column).
fn invert(m: &[[f64; 3]; 3], p: usize) -> [[f64; 3]; 3] {
    let mut a = *m;
    let mut inv = [[0.0; 3]; 3];
    for (i, row) in inv.iter_mut().enumerate().take(p) {
        row[i] = 1.0;
    }
    for col in 0..p {
        let pivot = (col..p)
            .max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))
            .unwrap_or(col);
        a.swap(col, pivot);
        inv.swap(col, pivot);
        let d = a[col][col];
        for j in 0..p {
            a[col][j] /= d;
            inv[col][j] /= d;
        }
        for r in 0..p {
            if r != col {
                let f = a[r][col];
                for j in 0..p {
                    a[r][j] -= f * a[col][j];
                    inv[r][j] -= f * inv[col][j];
                }
            }
        }
    }
    inv
}

impl fmt::Display for ResidualTrend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            ResidualTrend::Falling {
                rate,
                log_rate_error,
                laps_needed,
                laps,
            } => write!(
                f,
                "falling by a factor {rate:.3} per lap (ln q = {:.3e} ± {log_rate_error:.1e} over the last {laps} laps), about {laps_needed:.0} more laps needed (raise solver.max_laps, or record a transient passage)",
                rate.ln()
            ),
            ResidualTrend::Growing {
                rate,
                log_rate_error,
                laps,
            } => write!(
                f,
                "growing by a factor {rate:.3} per lap (ln q = {:.3e} ± {log_rate_error:.1e} over the last {laps} laps): the lap map moves away from its fixed point",
                rate.ln()
            ),
            ResidualTrend::Oscillating {
                ratio,
                period: 2,
                laps,
            } => write!(
                f,
                "oscillating with no trend between two levels a factor {ratio:.3} apart over the last {laps} laps (a 2-cycle of the lap map: a period-2 subharmonic response); record a transient passage"
            ),
            ResidualTrend::Oscillating {
                ratio,
                period,
                laps,
            } => write!(
                f,
                "repeating every {period} laps with no trend, between levels a factor {ratio:.3} apart, over the last {laps} laps (a {period}-cycle of the lap map: a period-{period} subharmonic response); record a transient passage"
            ),
            ResidualTrend::NoTrend {
                rate,
                log_rate_error,
                laps,
            } => write!(
                f,
                "no trend (factor {rate:.3} per lap, ln q = {:.3e} ± {log_rate_error:.1e}, not distinguishable from 1 over the last {laps} laps): the lap does not close (an irregular response, or a road roughened at the sample scale whose many small events make the lap map jump); record a transient passage",
                rate.ln()
            ),
            ResidualTrend::TooFew => write!(f, "too few laps to tell why"),
        }
    }
}

#[cfg(test)]
mod tests;
