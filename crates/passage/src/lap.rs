//! A steady lap's result and the two definitions every path shares: the load a road sample
//! receives (a window mean of the wheel force, from momentum) and the lap statistics.
//!
//! **Definitions (the same on every path):**
//! - the *load* of sample i is the mean wheel force [N] (tension positive: the road is pressed
//!   where it is negative) over the time the load window (the contact patch, or the cell for
//!   point contact) covers sample i, summed over the wheels; it is exact from momentum,
//!   `−m Δẏ/Δt` for the quarter car and the heave/pitch split for the half car;
//! - the *dynamic load coefficient* is the standard deviation over the samples of one wheel's
//!   window-mean loads, divided by that wheel's static load, the largest over the wheels (the
//!   spread of what the road receives, not of the instantaneous force: a force peak shorter than
//!   the window is smoothed as the road feels it);
//! - the *minimum contact force* is the static wheel load minus the largest window-mean tension,
//!   the smallest over the wheels [N]; below zero the wheel would lift off.

use crate::warm::WarmStart;

/// Which lap a driver records: the periodic one (from a warm start, or from the driver's rest
/// state) or the one after the approach laps of a transient passage (from the entry state).
#[derive(Debug, Clone, Copy)]
pub enum LapRun<'w> {
    /// The periodic lap from this warm start (`None`: the driver's rest state).
    Periodic(Option<&'w WarmStart>),
    /// The lap after `approach_laps` laps from the entry state (see [`crate::transient`]).
    Transient {
        /// Laps driven before the recorded one.
        approach_laps: usize,
    },
}

impl<'w> LapRun<'w> {
    /// The warm start of a periodic run (`None` for a transient one, which takes none).
    pub fn warm(&self) -> Option<&'w WarmStart> {
        match *self {
            LapRun::Periodic(warm) => warm,
            LapRun::Transient { .. } => None,
        }
    }
}

/// What a driver is asked to drive ([`crate::SteadyLapDriver::lap_into`]): the configuration,
/// the road (a periodic spline with the configured samples and spacing), which lap, and the
/// storage it may reuse.
#[derive(Debug)]
pub struct LapRequest<'a> {
    /// The passage configuration.
    pub config: &'a crate::config::PassageConfig,
    /// The ring as the wheel sees it.
    pub road: &'a washboard_road::PeriodicCubicSpline,
    /// The periodic lap from a warm start, or the transient passage.
    pub run: LapRun<'a>,
    /// Reusable storage (scratch only for a transient passage).
    pub work: &'a mut crate::work::PassageWork,
}

impl<'a> LapRequest<'a> {
    /// The request of `run` over `road` under `config`, reusing `work`.
    pub fn new(
        config: &'a crate::config::PassageConfig,
        road: &'a washboard_road::PeriodicCubicSpline,
        run: LapRun<'a>,
        work: &'a mut crate::work::PassageWork,
    ) -> Self {
        Self {
            config,
            road,
            run,
            work,
        }
    }
}

/// Counters and load statistics of one steady lap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LapStats {
    /// Laps driven until the lap start repeated (the recorded one included).
    pub laps: usize,
    /// Relative residual of the periodic state.
    pub residual: f64,
    /// Steps of the recorded lap (exact path: half-interval sub-steps; general path: accepted
    /// integrator steps).
    pub steps: usize,
    /// Mode switches (events) of the recorded lap.
    pub events: usize,
    /// Dynamic load coefficient [-] (see the module's definitions).
    pub dynamic_load_coefficient: f64,
    /// Minimum contact force [N] (see the module's definitions).
    pub min_contact_force: f64,
}

/// Contact statistics of one wheel over the recorded lap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelContact {
    /// Lift-offs (flights begun) within the lap [-].
    pub flights: usize,
    /// Fraction of the lap's duration the wheel is in contact with the road [-] (1 without
    /// flights).
    pub contact_fraction: f64,
    /// Duration of the longest flight [s] (0 without flights).
    pub longest_flight: f64,
}

impl WheelContact {
    /// A wheel in contact throughout the lap.
    pub const ALWAYS: WheelContact = WheelContact {
        flights: 0,
        contact_fraction: 1.0,
        longest_flight: 0.0,
    };
}

/// One steady lap: the load per road sample, the statistics and the warm start for the next
/// vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Lap {
    /// Load of each road sample [N], sample order, summed over the wheels.
    pub loads: Vec<f64>,
    /// Counters and statistics.
    pub stats: LapStats,
    /// Contact statistics per wheel (front first).
    pub contact: Vec<WheelContact>,
    /// The periodic state at the lap start, for the next vehicle.
    pub warm: WarmStart,
}

impl Lap {
    /// A placeholder lap (no loads, no wheels, a zero exact warm start) for
    /// [`crate::SteadyLapDriver::steady_lap_into`] to overwrite.
    pub fn empty() -> Self {
        Self {
            loads: Vec::new(),
            stats: LapStats {
                laps: 0,
                residual: f64::NAN,
                steps: 0,
                events: 0,
                dynamic_load_coefficient: f64::NAN,
                min_contact_force: f64::NAN,
            },
            contact: Vec::new(),
            warm: WarmStart::exact(0.0, 0.0, crate::ContactMode::SlipNegative),
        }
    }
}

/// The wheel positions [m] where the load window starts and stops covering each sample,
/// `x_i − a/2` (i = 0..N) then `x_i + a/2`, written into `positions` for a patch; empty for
/// the cell (point contact, whose cell means the exact paths compute themselves).
pub(crate) fn window_edges<'p>(
    config: &crate::config::PassageConfig,
    positions: &'p mut Vec<f64>,
) -> &'p [f64] {
    let (n, dx, w) = (config.samples, config.spacing, config.half_width());
    positions.clear();
    if matches!(config.window, crate::config::LoadWindow::Patch { .. }) {
        positions.extend(
            (0..n)
                .map(|i| i as f64 * dx - w)
                .chain((0..n).map(|i| i as f64 * dx + w)),
        );
    }
    positions
}

/// Window-mean forces [N] into `means` from a momentum-like quantity probed at the
/// [`window_edges`] of `config` (`probed`: the N values where the windows start, then the N
/// where they stop), `change` its change over the lap and `scale` as in [`window_means`];
/// `scratch` holds the probed values and the two window-time lists (storage reused).
pub(crate) fn probed_window_means_into(
    means: &mut Vec<f64>,
    config: &crate::config::PassageConfig,
    probed: impl Iterator<Item = f64>,
    (change, scale): (f64, f64),
    (q, t_in, t_out): (&mut Vec<f64>, &mut Vec<f64>, &mut Vec<f64>),
) {
    let (n, dx, w) = (config.samples, config.spacing, config.half_width());
    window_times_into(t_in, n, dx, config.speed, -w, 0.0);
    window_times_into(t_out, n, dx, config.speed, w, 0.0);
    probed_means_at(means, config, probed, (change, scale), (q, t_in, t_out));
}

/// The window times [s] of one configuration ([`window_times`] at the window edges `∓a/2`),
/// made once and kept by what they depend on: N, Δx, v and the window's half width, bit for
/// bit (a campaign's passages ask for the same ones every vehicle).
#[derive(Debug, Clone, Default)]
pub(crate) struct WindowTimes {
    /// `(N, Δx, v, a/2)` as bits (`None` before the first).
    key: Option<[u64; 4]>,
    /// Times [s] the windows start covering each sample.
    t_in: Vec<f64>,
    /// Times [s] the windows stop covering each sample.
    t_out: Vec<f64>,
}

impl WindowTimes {
    /// The times the windows of `config` start and stop covering each sample [s], made again
    /// only when N, Δx, v or the half width changed (the same values bit for bit either way).
    fn of(&mut self, config: &crate::config::PassageConfig) -> (&[f64], &[f64]) {
        let (n, dx, w) = (config.samples, config.spacing, config.half_width());
        let key = [n as u64, dx.to_bits(), config.speed.to_bits(), w.to_bits()];
        if self.key != Some(key) {
            window_times_into(&mut self.t_in, n, dx, config.speed, -w, 0.0);
            window_times_into(&mut self.t_out, n, dx, config.speed, w, 0.0);
            self.key = Some(key);
        }
        (&self.t_in, &self.t_out)
    }
}

/// [`probed_window_means_into`] with the window times kept in `times` (made on first use and
/// whenever the configuration's N, Δx, v or window changed) and `q` the probed values' storage:
/// the same means bit for bit.
pub(crate) fn probed_window_means_kept(
    means: &mut Vec<f64>,
    config: &crate::config::PassageConfig,
    probed: impl Iterator<Item = f64>,
    weights: (f64, f64),
    (q, times): (&mut Vec<f64>, &mut WindowTimes),
) {
    let (t_in, t_out) = times.of(config);
    probed_means_at(means, config, probed, weights, (q, t_in, t_out));
}

/// The window means of `probed` (stored into `q`) at the window times `t_in`, `t_out` [s].
fn probed_means_at(
    means: &mut Vec<f64>,
    config: &crate::config::PassageConfig,
    probed: impl Iterator<Item = f64>,
    (change, scale): (f64, f64),
    (q, t_in, t_out): (&mut Vec<f64>, &[f64], &[f64]),
) {
    let (n, w) = (config.samples, config.half_width());
    q.clear();
    q.extend(probed);
    window_means_into(
        means,
        t_in,
        &q[..n],
        t_out,
        &q[n..],
        change,
        2.0 * w / config.speed,
        scale,
    );
}

/// Times within a lap of duration `N Δx / v` when a wheel at `v t + offset` is at the positions
/// `i Δx + shift` (i = 0..N), wrapped into `[0, N Δx / v)`.
pub fn window_times(n: usize, spacing: f64, speed: f64, shift: f64, offset: f64) -> Vec<f64> {
    let mut times = Vec::with_capacity(n);
    window_times_into(&mut times, n, spacing, speed, shift, offset);
    times
}

/// [`window_times`] into `times` (its storage reused).
pub fn window_times_into(
    times: &mut Vec<f64>,
    n: usize,
    spacing: f64,
    speed: f64,
    shift: f64,
    offset: f64,
) {
    let length = n as f64 * spacing;
    times.clear();
    times.extend(
        (0..n)
            .map(|i| {
                washboard_road::wrap_onto_ring(i as f64 * spacing + shift - offset, length) / speed
            })
            .map(|t| if t >= length / speed { 0.0 } else { t }),
    );
}

/// Mean force over each sample's load window from a momentum-like quantity `q` sampled when the
/// window starts covering the sample (`q_in` at `t_in`) and stops (`q_out` at `t_out`):
/// `scale · Δq / Δt`. A window that wraps through the lap end adds the lap's change
/// `q(T) − q(0)` (zero once periodic, kept for exactness).
pub fn window_means(
    t_in: &[f64],
    q_in: &[f64],
    t_out: &[f64],
    q_out: &[f64],
    lap_change: f64,
    dt: f64,
    scale: f64,
) -> Vec<f64> {
    let mut means = Vec::with_capacity(t_in.len());
    window_means_into(&mut means, t_in, q_in, t_out, q_out, lap_change, dt, scale);
    means
}

/// [`window_means`] into `means` (its storage reused).
#[allow(clippy::too_many_arguments)]
pub fn window_means_into(
    means: &mut Vec<f64>,
    t_in: &[f64],
    q_in: &[f64],
    t_out: &[f64],
    q_out: &[f64],
    lap_change: f64,
    dt: f64,
    scale: f64,
) {
    means.clear();
    means.extend((0..t_in.len()).map(|i| {
        let mut dq = q_out[i] - q_in[i];
        if t_out[i] <= t_in[i] {
            dq += lap_change;
        }
        scale * dq / dt
    }));
}

/// Standard deviation (about the mean) and maximum of one wheel's window-mean loads [N].
pub fn spread_and_max(loads: &[f64]) -> (f64, f64) {
    let n = loads.len() as f64;
    let mean = loads.iter().sum::<f64>() / n;
    let var = loads.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / n;
    (
        var.sqrt(),
        loads.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    )
}

/// The dynamic load coefficient and the minimum contact force of a lap from each wheel's
/// window-mean loads and static load [N]: `(max_w std_w / S_w, min_w (S_w − max_w F̄_w))`.
pub fn load_statistics(wheels: &[(&[f64], f64)]) -> (f64, f64) {
    let mut dlc = f64::NEG_INFINITY;
    let mut min_contact = f64::INFINITY;
    for &(loads, static_load) in wheels {
        let (std, max) = spread_and_max(loads);
        dlc = dlc.max(std / static_load);
        min_contact = min_contact.min(static_load - max);
    }
    (dlc, min_contact)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{LoadWindow, PassageConfig};
    use washboard_integrator::Options;
    use washboard_vehicle::ContactLaw;
    use washboard_vehicle::hybrid::SteadySettings;

    fn patch(speed: f64, length: f64) -> PassageConfig {
        PassageConfig {
            speed,
            spacing: 0.1,
            samples: 40,
            window: LoadWindow::Patch { length },
            gravity: 9.81,
            contact: ContactLaw::Bilateral,
            options: Options::default(),
            steady: SteadySettings {
                tol: 1e-10,
                max_periods: 10,
                give_up_early: false,
            },
        }
    }

    #[test]
    fn kept_window_times_are_those_of_the_configuration_asked_for() {
        // Each configuration's times are `window_times` at the edges ∓a/2, whether made
        // afresh or kept from the same configuration before; a changed speed or patch makes
        // them again. The first window starts a/2 before sample 0: at (L − a/2)/v, L = N Δx.
        let mut kept = WindowTimes::default();
        for c in [
            patch(2.0, 0.3),
            patch(2.0, 0.3),
            patch(3.0, 0.3),
            patch(3.0, 0.5),
        ] {
            let w = c.half_width();
            let (t_in, t_out) = kept.of(&c);
            let bits = |t: &[f64]| t.iter().map(|t| t.to_bits()).collect::<Vec<_>>();
            let fresh = |shift| window_times(c.samples, c.spacing, c.speed, shift, 0.0);
            assert_eq!(bits(t_in), bits(&fresh(-w)));
            assert_eq!(bits(t_out), bits(&fresh(w)));
            let ring = c.samples as f64 * c.spacing;
            assert!((t_in[0] - (ring - w) / c.speed).abs() < 1e-12);
            assert!((t_out[0] - w / c.speed).abs() < 1e-12);
        }
    }
}
