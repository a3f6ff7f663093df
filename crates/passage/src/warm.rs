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
            WarmStart::Exact { y, ydot, .. } => y.is_finite() && ydot.is_finite(),
            WarmStart::General { state, .. } => state.iter().all(|v| v.is_finite()),
        }
    }
}
