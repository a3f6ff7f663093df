//! The unilateral contact of a wheel (or of the lumped model's suspension end) with the road:
//! the mode of one axle (suspension slip/stick and contact/flight) and the two switching laws.
//!
//! **Definition (shared by every path):** displacements from static equilibrium. A tyre's total
//! compression is `δ = δ_s − (y_u − u)` with `δ_s = S_w / c_t` (`S_w` the wheel's static load);
//! the wheel is in contact iff `δ > 0` and `N = c_t δ + d_t δ̇ > 0` (a damped tyre releases when
//! `N` reaches 0, not δ). In flight the tyre force is 0 (the dynamic tyre force is `S_w`) and the
//! road receives nothing. Lift-off: `N` falls through 0 in contact; landing: `min(δ, N)` rises
//! through 0 in flight (both positive again; `N` evaluated as if the tyre touched). For the
//! lumped model (no wheel) the same with the suspension's road end (massless) in place of the
//! tyre: `N = S − F`, and the end rests at the suspension's free length `x_free` in flight
//! (`F(x_free) = S`), so its "compression" is `x_free − (y − u)`.

use crate::{ContactMode, Suspension};
use serde::{Deserialize, Serialize};

/// The mode of one axle: its suspension element's mode and whether its wheel flies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct AxleMode {
    /// The suspension element's mode (slip ±, stick); meaningless for the lumped model in
    /// flight (its element is unloaded).
    pub suspension: ContactMode,
    /// True while the wheel (or the lumped suspension's end) is off the road.
    pub flight: bool,
}

impl AxleMode {
    /// In contact with the suspension in `mode`.
    pub fn ground(mode: ContactMode) -> Self {
        Self {
            suspension: mode,
            flight: false,
        }
    }
}

/// The contact switching function: in contact `N` (lift-off when it falls through 0); in flight
/// `min(δ, N)` (landing when it rises through 0). `compression` δ [m] and `normal` N [N] as in
/// the module's definition.
#[inline]
pub fn contact_switch(flight: bool, compression: f64, normal: f64) -> f64 {
    if flight {
        compression.min(normal)
    } else {
        normal
    }
}

/// The free length `x_free` [m] of a suspension carrying the static load `S` [N]: the root of
/// `c x + c₃ x³ = S` (the spring force from static equilibrium equals the load it carried),
/// by Newton from the linear guess (the cubic is monotone for `c, c₃ ≥ 0`).
pub fn free_length(s: &Suspension, static_load: f64) -> f64 {
    let mut x = static_load / s.stiffness;
    if s.cubic_stiffness == 0.0 {
        return x;
    }
    for _ in 0..100 {
        let f = s.spring_force(x) - static_load;
        let df = s.stiffness + 3.0 * s.cubic_stiffness * x * x;
        let dx = f / df;
        x -= dx;
        if dx.abs() <= 4.0 * f64::EPSILON * x.abs() {
            break;
        }
    }
    x
}

/// Counts of flights over one recorded lap from its start mode and its events.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightCount {
    /// Lift-offs within the lap.
    pub flights: usize,
    /// Fraction of the lap in contact [-].
    pub contact_fraction: f64,
    /// Longest flight [s]; a flight through the lap's end joins the one at its start (the lap
    /// is periodic).
    pub longest_flight: f64,
}

/// The flight statistics of one wheel over a lap `[t0, t0 + period]` that starts in flight
/// `start_flight`, from the times and flight flags after each of its mode changes (time order).
pub fn count_flights(
    t0: f64,
    period: f64,
    start_flight: bool,
    changes: impl IntoIterator<Item = (f64, bool)>,
) -> FlightCount {
    let mut flying = start_flight;
    let mut since = t0;
    let mut flights = 0;
    let mut total = 0.0;
    let mut longest: f64 = 0.0;
    let mut first: Option<f64> = None; // the flight running at the lap start, when it ends
    for (t, f) in changes {
        if f == flying {
            continue;
        }
        if flying {
            let d = t - since;
            total += d;
            if since == t0 && start_flight && first.is_none() {
                first = Some(d);
            } else {
                longest = longest.max(d);
            }
        } else {
            flights += 1;
        }
        flying = f;
        since = t;
    }
    if flying {
        let d = t0 + period - since;
        total += d;
        // a flight through the lap end continues into the (periodic) start
        let joined = if since == t0 && start_flight {
            d
        } else {
            d + first.take().unwrap_or(0.0)
        };
        longest = longest.max(joined);
    }
    if let Some(d) = first {
        longest = longest.max(d);
    }
    FlightCount {
        flights: if start_flight && flights == 0 && flying {
            // airborne the whole lap: one flight that never ends
            1
        } else {
            flights
        },
        contact_fraction: (1.0 - total / period).clamp(0.0, 1.0),
        longest_flight: longest,
    }
}
