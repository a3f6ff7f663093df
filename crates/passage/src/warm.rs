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
        /// Speed [m/s] of the lap this state is periodic on, where the driver records a drift
        /// (the exact two-mass path); absent otherwise.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        speed: Option<f64>,
        /// Change of `state` from the previous vehicle of the class to this one, both periodic
        /// at `speed` (see [`WarmStart::general_start`]).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        drift: Option<Vec<f64>>,
        /// Change of `drift` from the previous vehicle's (a second difference of the periodic
        /// states at `speed`); with it the next vehicle starts from
        /// `state + drift + drift_change`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        drift_change: Option<Vec<f64>>,
    },
}

/// The steady lap from an extrapolated `start` by `steady`, or, where that finds none and
/// `plain` (the warm start's periodic state itself) is given, the steady lap from `plain`: a
/// change of regime between the vehicles is where the drift stops predicting, and an
/// extrapolation is not the last word before a passage fails.
pub(crate) fn steady_from_extrapolated<S, T, E>(
    start: S,
    plain: Option<S>,
    mut steady: impl FnMut(S) -> Result<T, E>,
) -> Result<T, E> {
    match (steady(start), plain) {
        (Err(_), Some(plain)) => steady(plain),
        (result, _) => result,
    }
}

/// How far [`WarmStart::general_start`] extrapolates the class's periodic states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Extrapolation {
    /// `state + drift`.
    Linear,
    /// `state + drift + drift_change`.
    Quadratic,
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
            WarmStart::General {
                state,
                drift,
                drift_change,
                ..
            } => state
                .iter()
                .chain(drift.iter().flatten())
                .chain(drift_change.iter().flatten())
                .all(|v| v.is_finite()),
        }
    }

    /// A general warm start from a periodic state alone (no speed, no drift): `state`, one
    /// suspension mode per wheel and, per wheel, whether it flies (empty: none does).
    pub fn general(state: Vec<f64>, modes: Vec<ContactMode>, flight: Vec<bool>) -> Self {
        WarmStart::General {
            state,
            modes,
            flight,
            speed: None,
            drift: None,
            drift_change: None,
        }
    }

    /// The start state vector of the next lap at `speed` [m/s] from a general warm start: the
    /// periodic states of the class extrapolated to `order`, `state + drift + drift_change`
    /// (quadratic) or `state + drift` (linear) as far as they were recorded at this very speed
    /// with the state's length, else `state`. `None` for an exact warm start.
    ///
    /// Which order where: one Newton step from a start off by `r` leaves about `K r²`.
    /// - The two-mass cascade with flights takes the quadratic one: there `K` is about 1e-2,
    ///   so to meet 1e-10 in one step the start must lie within 1e-4, which the linear
    ///   extrapolation misses on most of that cascade's vehicles (1e-3 to 1e-5 off) and the
    ///   quadratic one meets on most (2063 laps for 1000 vehicles instead of 2738).
    /// - The lumped car's flight mode takes the linear one. On fig7 at 1 000 vehicles (880 of
    ///   them flying) the linear start needs 2 716 flight laps, against 3 029 from the periodic
    ///   state itself, and every vehicle finds its periodic lap on the exact flight mode. From
    ///   the quadratic start the vehicles settle on other periodic laps from about vehicle 130
    ///   on (several stable ones coexist on a road with flights), and 210 of them then find
    ///   none on the exact flight mode and are driven on the general path, 3.8× slower.
    pub fn general_start(&self, speed: f64, order: Extrapolation) -> Option<Vec<f64>> {
        let WarmStart::General {
            state,
            speed: recorded,
            drift,
            drift_change,
            ..
        } = self
        else {
            return None;
        };
        let fits = |d: &&Vec<f64>| *recorded == Some(speed) && d.len() == state.len();
        let linear = drift.as_ref().filter(fits);
        let quadratic = linear
            .and(drift_change.as_ref().filter(fits))
            .filter(|_| order == Extrapolation::Quadratic);
        let mut start = state.clone();
        for d in [linear, quadratic].into_iter().flatten() {
            start.iter_mut().zip(d).for_each(|(x, dx)| *x += dx);
        }
        Some(start)
    }

    /// The general warm start for the next vehicle from the periodic `state` (with its `modes`
    /// and `flight`) of a lap at `speed` [m/s] that started from `previous`: the drift is
    /// recorded where `previous` is a general warm start periodic at the same speed with a
    /// state of the same length, and its change where `previous` had a drift too.
    pub fn general_after(
        previous: Option<&WarmStart>,
        speed: f64,
        state: Vec<f64>,
        modes: Vec<ContactMode>,
        flight: Vec<bool>,
    ) -> Self {
        let difference =
            |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(x, x0)| x - x0).collect() };
        let (drift, drift_change) = match previous {
            Some(WarmStart::General {
                state: before,
                speed: Some(s),
                drift: before_drift,
                ..
            }) if *s == speed && before.len() == state.len() => {
                let drift = difference(&state, before);
                let change = before_drift
                    .as_ref()
                    .filter(|d| d.len() == state.len())
                    .map(|d| difference(&drift, d));
                (Some(drift), change)
            }
            _ => (None, None),
        };
        WarmStart::General {
            state,
            modes,
            flight,
            speed: Some(speed),
            drift,
            drift_change,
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

    #[test]
    fn the_general_drift_is_recorded_and_extrapolated_at_one_speed_only() {
        let modes = vec![ContactMode::SlipPositive];
        let after = |previous: Option<&WarmStart>, speed: f64, state: Vec<f64>| {
            WarmStart::general_after(previous, speed, state, modes.clone(), vec![true])
        };
        let first = after(None, 1.5, vec![1.0, 2.0, 3.0, 4.0]);
        assert_eq!(
            first.general_start(1.5, Extrapolation::Quadratic),
            Some(vec![1.0, 2.0, 3.0, 4.0])
        );
        let second = after(Some(&first), 1.5, vec![1.5, 1.5, 3.25, 4.0]);
        assert_eq!(
            second.general_start(1.5, Extrapolation::Quadratic),
            Some(vec![2.0, 1.0, 3.5, 4.0])
        );
        // The third: a quadratic through the three periodic states (drift 0.5 then 1.0 in
        // the first entry: 2.5 + 1.0 + 0.5).
        let third = after(Some(&second), 1.5, vec![2.5, 1.0, 3.5, 4.0]);
        assert_eq!(
            third.general_start(1.5, Extrapolation::Quadratic),
            Some(vec![4.0, 0.5, 3.75, 4.0])
        );
        // Linear: the last drift alone (2.5 + 1.0), with a drift change recorded.
        assert_eq!(
            third.general_start(1.5, Extrapolation::Linear),
            Some(vec![3.5, 0.5, 3.75, 4.0])
        );
        let quadratic = |k: f64| 1.0 + 0.5 * k + 0.25 * k * k;
        let mut q = after(None, 1.5, vec![quadratic(0.0)]);
        for k in 1..5 {
            q = after(Some(&q), 1.5, vec![quadratic(k as f64)]);
        }
        assert_eq!(
            q.general_start(1.5, Extrapolation::Quadratic),
            Some(vec![quadratic(5.0)])
        );
        // Another speed: the state alone, and no drift across speeds.
        assert_eq!(
            second.general_start(1.2, Extrapolation::Quadratic),
            Some(vec![1.5, 1.5, 3.25, 4.0])
        );
        let other = after(Some(&second), 1.2, vec![0.0; 4]);
        assert_eq!(
            other.general_start(1.2, Extrapolation::Quadratic),
            Some(vec![0.0; 4])
        );
        // A state of another length (another vehicle) records no drift.
        let longer = after(Some(&second), 1.5, vec![0.0; 6]);
        assert_eq!(
            longer.general_start(1.5, Extrapolation::Quadratic),
            Some(vec![0.0; 6])
        );
        // A general warm start without speed (the general drivers, old checkpoints): none.
        let bare = WarmStart::general(vec![1.0, 2.0], modes.clone(), Vec::new());
        assert_eq!(
            bare.general_start(1.5, Extrapolation::Quadratic),
            Some(vec![1.0, 2.0])
        );
        assert_eq!(
            WarmStart::exact(0.0, 0.0, modes[0]).general_start(1.5, Extrapolation::Quadratic),
            None
        );
        // A non-finite drift is not a finite warm start.
        let WarmStart::General { state, flight, .. } = second.clone() else {
            unreachable!()
        };
        let bad = WarmStart::General {
            state,
            modes: modes.clone(),
            flight,
            speed: Some(1.5),
            drift: Some(vec![0.0; 4]),
            drift_change: Some(vec![0.0, f64::INFINITY, 0.0, 0.0]),
        };
        assert!(!bad.is_finite() && second.is_finite());
        // Serialised without the new fields when absent, and read back from a form without
        // them (a checkpoint written before they were recorded).
        let json = serde_json::to_string(&bare).unwrap();
        assert!(!json.contains("speed") && !json.contains("drift"), "{json}");
        let back: WarmStart = serde_json::from_str(&json).unwrap();
        assert_eq!(back, bare);
        let json = serde_json::to_string(&third).unwrap();
        assert_eq!(serde_json::from_str::<WarmStart>(&json).unwrap(), third);
    }
}
