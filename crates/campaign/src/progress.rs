//! How long runs show progress: a bar on a terminal, a plain line every few seconds otherwise
//! (the log of a batch job), or nothing. Shared by multipass campaigns and sweeps.

use std::time::Duration;

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ProgressMode {
    /// An indicatif bar on stderr (stderr is a terminal).
    Bar,
    /// A plain line on stderr at the start, every `interval`, and at the end.
    Lines {
        /// Time between two lines.
        interval: Duration,
    },
    /// Nothing.
    Quiet,
}

impl ProgressMode {
    /// A bar when stderr is a terminal, else lines every `WASHBOARD_PROGRESS_SECONDS` seconds
    /// (default 10).
    pub fn detect() -> ProgressMode {
        use std::io::IsTerminal;
        if std::io::stderr().is_terminal() {
            return ProgressMode::Bar;
        }
        let seconds = std::env::var("WASHBOARD_PROGRESS_SECONDS")
            .ok()
            .and_then(|s| s.trim().parse::<f64>().ok())
            .filter(|s| s.is_finite() && *s > 0.0)
            .unwrap_or(10.0);
        ProgressMode::Lines {
            interval: Duration::from_secs_f64(seconds),
        }
    }
}
