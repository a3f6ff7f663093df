//! Transient passages, and the choice between a periodic and a transient passage.
//!
//! # The two kinds of passage
//! - A **periodic** passage ([`Passage::steady_lap_into`]) records the lap whose start state
//!   repeats: the vehicle's response to the ring *as if it had driven it forever*. It models a
//!   vehicle whose memory of anything before the ring has died out, and is the right choice
//!   wherever such a lap exists and the search finds it within `max_laps` (the campaign's warm
//!   starts make that cheap: one to three laps per vehicle).
//! - A **transient** passage ([`Passage::transient_lap_into`]) models a vehicle *arriving*: it
//!   starts from a defined entry state (below), drives `approach_laps` laps of the ring and
//!   records the next lap's loads exactly as a periodic lap's are recorded (the same [`Lap`],
//!   [`crate::LapStats`]: `laps` = `approach_laps + 1`, `residual` = the recorded lap's own
//!   relative state change, in the norm of the periodic search). It always exists and costs
//!   `approach_laps + 1` laps, whatever the dynamics: choose it where the response has no
//!   periodic lap (irregular bouncing under unilateral contact, e.g. fig7's 1 kg lumped car
//!   from vehicle 1728 on), or where a deterministic cost matters more than the steady state.
//!   Where a periodic lap exists and attracts, the transient lap approaches it as the lap
//!   map's contraction to the power `approach_laps` (a damped linear car: `|e^{λ T}|^n`, `λ`
//!   its slowest eigenvalue and `T = N Δx / v`), so a few laps suffice for a well damped car.
//!   It takes no warm start: the same road gives the same loads bit for bit, whichever vehicle
//!   came before, on any thread and after any resume.
//! - **Auto** ([`PassageMode::Auto`] in [`Passage::lap_into`]) tries the periodic lap and, on
//!   the one error that says none was found ([`PassageError::is_not_periodic`]), records the
//!   transient passage instead and says so ([`PassageOutcome`]). Its periodic search ends
//!   early (`give_up_early` of the steady settings) once its residuals show it will not
//!   converge within the laps left ([`washboard_vehicle::residual_trend::will_not_converge`]:
//!   a full window of residuals growing, oscillating, without trend, or falling too slowly),
//!   so a vehicle without a periodic lap costs a few laps, not `max_laps` of them.
//!
//! # The entry state
//! The vehicle arrives at speed v from a flat approach that meets the ring at x = 0 at the
//! ring's height there (so the wheel's path is continuous; its slope changes at x = 0 from 0
//! to the ring's `u'(0)`). It has rested on that approach, so every velocity is zero and every
//! spring has its static deflection. In the vehicle models' coordinates (displacements from
//! static equilibrium on a road at height 0, gravity taken up by the static deflection) that is,
//! with `u₀ = u(0)` the ring's elevation at x = 0 — not 0: a road worn or raised by earlier
//! passes starts the body displaced with it, never with a spring jolted by the road's height:
//! - **lumped quarter car** (exact and general, either contact law): `y = u₀`, `ẏ = 0`;
//! - **two-mass quarter car** (exact and general): `y_s = y_u = u₀`, `ẏ_s = ẏ_u = 0` (the
//!   tyre at its static deflection, the wheel on the road surface);
//! - **half cars** (lumped and wheeled), whose axles stand at `s_f` ahead of and `s_r` behind
//!   x = 0: the car at rest on the straight approach through the road points under its axles,
//!   `u_f = u(s_f)`, `u_r = u(−s_r)` (the ring's heights there; flat where they are equal):
//!   heave `z = (s_r u_f + s_f u_r)/(s_f + s_r)`, pitch `θ = (u_f − u_r)/(s_f + s_r)`, so each
//!   suspension sits at its static deflection over its own road point; rates zero; the wheeled
//!   half car's wheels on their road points, `y_uf = u_f`, `y_ur = u_r`, at rest.
//!
//! Contact modes are those the models choose for that state (the slip direction from the sign
//! of the relative velocity `−v u'(0)`, a wheel in contact unless its force is negative).
//!
//! # Scenario mapping
//! `solver.passage = "periodic" | "transient" | "auto"` and `solver.approach_laps = n` map to
//! [`PassageMode::Periodic`], [`PassageMode::Transient`]`{ approach_laps: n }` and
//! [`PassageMode::Auto`]`{ approach_laps: n }` ([`PassageMode::from_name`]); the default of
//! `approach_laps` is [`DEFAULT_APPROACH_LAPS`].

use crate::Passage;
use crate::config::PassageConfig;
use crate::driver::SteadyLapDriver;
use crate::error::PassageError;
use crate::lap::Lap;
use crate::warm::WarmStart;
use crate::work::PassageWork;
use washboard_road::{PeriodicCubicSpline, RoadProfile};
use washboard_vehicle::hybrid::SteadySettings;

/// Approach laps of a transient passage when the scenario names none: the entry disturbance
/// of a damped car has then decayed by its lap contraction squared, and the passage costs 3
/// laps.
pub const DEFAULT_APPROACH_LAPS: usize = 2;

/// Which passage records a vehicle's loads (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PassageMode {
    /// The periodic lap only ([`Passage::steady_lap_into`]; an error where none is found).
    Periodic,
    /// The transient passage only ([`Passage::transient_lap_into`]).
    Transient {
        /// Laps driven from the entry state before the recorded lap.
        approach_laps: usize,
    },
    /// The periodic lap, and the transient passage where the search finds none.
    Auto {
        /// Approach laps of the transient passage, where it is used.
        approach_laps: usize,
    },
}

impl PassageMode {
    /// The mode a scenario names (`"periodic"`, `"transient"` or `"auto"`), with its
    /// `approach_laps` (ignored by `"periodic"`); `None` for any other name.
    pub fn from_name(name: &str, approach_laps: usize) -> Option<Self> {
        match name {
            "periodic" => Some(PassageMode::Periodic),
            "transient" => Some(PassageMode::Transient { approach_laps }),
            "auto" => Some(PassageMode::Auto { approach_laps }),
            _ => None,
        }
    }
}

impl Default for PassageMode {
    /// The periodic passage (the behaviour before transient passages existed).
    fn default() -> Self {
        PassageMode::Periodic
    }
}

/// Which kind of passage recorded a lap.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PassageKind {
    /// The periodic lap.
    Periodic,
    /// A transient passage's lap.
    Transient,
}

/// What [`Passage::lap_into`] did.
#[derive(Debug)]
pub struct PassageOutcome {
    /// The kind of passage whose lap was recorded.
    pub kind: PassageKind,
    /// Under [`PassageMode::Auto`], the periodic search's error that made it record the
    /// transient passage; `None` otherwise.
    pub periodic_error: Option<PassageError>,
}

impl PassageOutcome {
    /// The warning a caller records where an automatic choice fell back to the transient
    /// passage, `None` otherwise.
    pub fn warning(&self) -> Option<String> {
        self.periodic_error.as_ref().map(|e| {
            format!("{e}; recorded a transient passage instead (solver.passage = \"auto\")")
        })
    }
}

impl Passage {
    /// The transient passage over `road` (see the module docs): from the entry state,
    /// `approach_laps` laps, then the next lap recorded. Takes no warm start; the returned
    /// lap's [`Lap::warm`] is the state at its end (no drift), a start for a periodic search.
    pub fn transient_lap(
        &self,
        road: &PeriodicCubicSpline,
        approach_laps: usize,
    ) -> Result<Lap, PassageError> {
        let mut lap = Lap::empty();
        self.transient_lap_into(road, approach_laps, &mut PassageWork::new(), &mut lap)?;
        Ok(lap)
    }

    /// [`Self::transient_lap`] into `lap`, with `work` as scratch storage (every field of
    /// `lap` is overwritten; neither `work` nor `lap`'s old contents change the result).
    pub fn transient_lap_into(
        &self,
        road: &PeriodicCubicSpline,
        approach_laps: usize,
        work: &mut PassageWork,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        self.driver
            .transient_lap_into(&self.config, road, approach_laps, work, lap)
    }

    /// The lap `mode` asks for into `lap` (see [`PassageMode`]): [`Self::steady_lap_into`]
    /// from `warm`, [`Self::transient_lap_into`], or the periodic lap with the transient
    /// passage where the search finds none. Says which kind was recorded, and why the periodic
    /// lap was not.
    pub fn lap_into(
        &self,
        mode: PassageMode,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
        work: &mut PassageWork,
        lap: &mut Lap,
    ) -> Result<PassageOutcome, PassageError> {
        let outcome = |kind, periodic_error| PassageOutcome {
            kind,
            periodic_error,
        };
        match mode {
            PassageMode::Periodic => {
                self.steady_lap_into(road, warm, work, lap)?;
                Ok(outcome(PassageKind::Periodic, None))
            }
            PassageMode::Transient { approach_laps } => {
                self.transient_lap_into(road, approach_laps, work, lap)?;
                Ok(outcome(PassageKind::Transient, None))
            }
            PassageMode::Auto { approach_laps } => {
                // The periodic search may end early: it has the transient passage to fall
                // back on (see `washboard_vehicle::residual_trend::will_not_converge`).
                let steady = SteadySettings {
                    give_up_early: true,
                    ..self.config.steady
                };
                let config = PassageConfig {
                    steady,
                    ..self.config
                };
                let periodic = self.driver.steady_lap_into(&config, road, warm, work, lap);
                match periodic {
                    Ok(()) => Ok(outcome(PassageKind::Periodic, None)),
                    Err(e) if e.is_not_periodic() => {
                        self.transient_lap_into(road, approach_laps, work, lap)?;
                        Ok(outcome(PassageKind::Transient, Some(e)))
                    }
                    Err(e) => Err(e),
                }
            }
        }
    }
}

/// The ring's elevation `u(0)` [m] at the entry x = 0: a one-wheel car's entry displacement.
pub(crate) fn entry_height(road: &PeriodicCubicSpline) -> f64 {
    road.elevation(0.0)
}

/// A half car's entry `(z, θ, u_f, u_r)` [m, rad, m, m] with its axles at `s_f` [m] ahead of
/// and `s_r` [m] behind x = 0 (see the module docs).
pub(crate) fn axle_entry(road: &PeriodicCubicSpline, sf: f64, sr: f64) -> [f64; 4] {
    let (uf, ur) = (road.elevation(sf), road.elevation(-sr));
    [
        (uf * sr + ur * sf) / (sf + sr),
        (uf - ur) / (sf + sr),
        uf,
        ur,
    ]
}
