//! The vehicle state carried from one lap to the next vehicle's (warm start), serialisable so a
//! checkpoint can hold it.

use serde::{Deserialize, Serialize};
pub use washboard_vehicle::ContactMode;

/// The periodic state at a lap start, handed to the next vehicle as its start.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WarmStart {
    /// Exact quarter car: y [m], ẏ [m/s] and the contact mode.
    Exact {
        /// Body displacement y [m].
        y: f64,
        /// Body velocity ẏ [m/s].
        ydot: f64,
        /// Contact mode.
        mode: ContactMode,
        /// Speed [m/s] of the lap this state is periodic on; absent where not recorded (a
        /// checkpoint written before it was, or a state made by hand): then no drift is
        /// extrapolated from it.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        speed: Option<f64>,
        /// Change `(Δy [m], Δẏ [m/s])` of the periodic state from the previous vehicle of the
        /// class to this one, both at `speed`; the next vehicle at that speed starts from
        /// `(y, ẏ) + drift` (see [`WarmStart::exact_start`]).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        drift: Option<[f64; 2]>,
    },
    /// General integrator: the state vector at the lap start (quarter car `(y, ẏ)`, half car
    /// `(z, ż, θ, θ̇)`) and one contact mode per wheel (front first).
    General {
        /// State vector [m, m/s, rad, rad/s].
        state: Vec<f64>,
        /// Contact mode per wheel.
        modes: Vec<ContactMode>,
        /// Per wheel, whether it flies at the lap start (unilateral contact); absent from the
        /// serialised form while every wheel is on the road (so the checkpoints of runs without
        /// lift-off are unchanged), and then read back as empty.
        #[serde(default, skip_serializing_if = "all_grounded")]
        flight: Vec<bool>,
    },
}

/// True when no wheel flies (an empty list included).
fn all_grounded(flight: &[bool]) -> bool {
    flight.iter().all(|f| !f)
}

impl WarmStart {
    /// Whether wheel `i` flies at the lap start (false when not recorded).
    pub fn flies(&self, i: usize) -> bool {
        match self {
            WarmStart::General { flight, .. } => flight.get(i).copied().unwrap_or(false),
            WarmStart::Exact { .. } => false,
        }
    }

    /// True when every number is finite.
    pub fn is_finite(&self) -> bool {
        match self {
            WarmStart::Exact { y, ydot, drift, .. } => {
                y.is_finite()
                    && ydot.is_finite()
                    && drift.is_none_or(|d| d.iter().all(|v| v.is_finite()))
            }
            WarmStart::General { state, .. } => state.iter().all(|v| v.is_finite()),
        }
    }

    /// An exact path's warm start from its periodic state alone (no speed, no drift).
    pub fn exact(y: f64, ydot: f64, mode: ContactMode) -> Self {
        WarmStart::Exact {
            y,
            ydot,
            mode,
            speed: None,
            drift: None,
        }
    }

    /// The start `(y, ẏ, mode)` of the next lap at `speed` [m/s] from an exact warm start:
    /// its periodic state plus its drift where both were recorded at this very speed (a
    /// linear extrapolation of the class's periodic states: the road changes by about the same
    /// between consecutive vehicles, so the start lands about the change's own variation off
    /// the new periodic state, against the whole change without it), else the periodic state.
    /// `None` for a general warm start.
    pub fn exact_start(&self, speed: f64) -> Option<(f64, f64, ContactMode)> {
        match *self {
            WarmStart::Exact {
                y,
                ydot,
                mode,
                speed: Some(s),
                drift: Some([dy, dv]),
            } if s == speed => Some((y + dy, ydot + dv, mode)),
            WarmStart::Exact { y, ydot, mode, .. } => Some((y, ydot, mode)),
            WarmStart::General { .. } => None,
        }
    }

    /// The exact warm start for the next vehicle from the periodic state `(y, ẏ, mode)` of a
    /// lap at `speed` [m/s] that started from `previous`: the drift is recorded where
    /// `previous` is an exact warm start periodic at the same speed.
    pub fn exact_after(
        previous: Option<&WarmStart>,
        speed: f64,
        (y, ydot, mode): (f64, f64, ContactMode),
    ) -> Self {
        let drift = match previous {
            Some(WarmStart::Exact {
                y: y0,
                ydot: v0,
                speed: Some(s),
                ..
            }) if *s == speed => Some([y - y0, ydot - v0]),
            _ => None,
        };
        WarmStart::Exact {
            y,
            ydot,
            mode,
            speed: Some(speed),
            drift,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_drift_is_recorded_and_extrapolated_at_one_speed_only() {
        let mode = ContactMode::SlipPositive;
        // The first vehicle (no warm start) records its speed but no drift.
        let first = WarmStart::exact_after(None, 0.8, (1.0, 2.0, mode));
        assert_eq!(first.exact_start(0.8), Some((1.0, 2.0, mode)));
        // The second at the same speed: the drift is the change of the periodic state.
        let second = WarmStart::exact_after(Some(&first), 0.8, (1.5, 1.75, mode));
        assert_eq!(second.exact_start(0.8), Some((2.0, 1.5, mode)));
        // At another speed the periodic state alone, and no drift is recorded across speeds.
        assert_eq!(second.exact_start(0.9), Some((1.5, 1.75, mode)));
        let other = WarmStart::exact_after(Some(&second), 0.9, (3.0, 4.0, mode));
        assert_eq!(other.exact_start(0.9), Some((3.0, 4.0, mode)));
        // A warm start without a speed (a checkpoint written before it was recorded) gives none.
        let bare = WarmStart::exact(1.0, 2.0, mode);
        assert_eq!(bare.exact_start(0.8), Some((1.0, 2.0, mode)));
        let after = WarmStart::exact_after(Some(&bare), 0.8, (1.5, 2.0, mode));
        assert_eq!(after.exact_start(0.8), Some((1.5, 2.0, mode)));
        // A non-finite drift is not a finite warm start.
        let bad = WarmStart::Exact {
            y: 0.0,
            ydot: 0.0,
            mode,
            speed: Some(0.8),
            drift: Some([f64::NAN, 0.0]),
        };
        assert!(!bad.is_finite());
        assert!(second.is_finite());
    }
}
