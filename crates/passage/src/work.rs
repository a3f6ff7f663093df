//! Buffers a passage reuses from one lap to the next (one per campaign), so that the steady
//! loop allocates nothing after its first vehicle on the drivers that support it.

use washboard_vehicle::exact::LapWorkspace;

/// Reusable storage for [`crate::SteadyLapDriver::steady_lap_into`]: the exact path's lap
/// workspace and the patch windows' positions, velocities and times. Empty when made; sized
/// by the first lap.
#[derive(Debug, Clone, Default)]
pub struct PassageWork {
    /// The exact path's steady lap, trace and probe buffers.
    pub(crate) exact: LapWorkspace,
    /// Wheel positions [m] probed on the exact path (the patch's window edges).
    pub(crate) positions: Vec<f64>,
    /// ẏ [m/s] at those positions.
    pub(crate) ydot: Vec<f64>,
    /// Times [s] the windows start covering each sample.
    pub(crate) t_in: Vec<f64>,
    /// Times [s] the windows stop covering each sample.
    pub(crate) t_out: Vec<f64>,
    /// The exact driver's window times, made once per configuration.
    pub(crate) window_times: crate::lap::WindowTimes,
}

impl PassageWork {
    /// An empty workspace.
    pub fn new() -> Self {
        Self::default()
    }
}
