//! Observers of a campaign: the progress bar and warnings on a terminal, checkpoints, or
//! several at once.

use super::CampaignState;
use crate::progress::ProgressMode;
use std::time::{Duration, Instant};
use washboard_error::Error;

/// What a campaign reports while it runs. Every method has a default that does nothing.
pub trait Observer {
    /// The campaign starts with `done` of `total` vehicles already driven.
    fn started(&mut self, _done: usize, _total: usize) {}
    /// A passage finished; `state` holds it. An error stops the campaign.
    fn passed(&mut self, _state: &CampaignState) -> Result<(), Error> {
        Ok(())
    }
    /// A warning as it happens (it is also in the result where it matters there).
    fn warning(&mut self, _message: &str) {}
    /// The campaign stopped (finished or failed); flush what is pending.
    fn finished(&mut self) -> Result<(), Error> {
        Ok(())
    }
}

/// Observes nothing.
impl Observer for () {}

/// Several observers, called in order.
pub struct Observers<'a>(pub Vec<&'a mut dyn Observer>);

impl Observer for Observers<'_> {
    fn started(&mut self, done: usize, total: usize) {
        for o in &mut self.0 {
            o.started(done, total);
        }
    }

    fn passed(&mut self, state: &CampaignState) -> Result<(), Error> {
        for o in &mut self.0 {
            o.passed(state)?;
        }
        Ok(())
    }

    fn warning(&mut self, message: &str) {
        for o in &mut self.0 {
            o.warning(message);
        }
    }

    fn finished(&mut self) -> Result<(), Error> {
        let mut first = Ok(());
        for o in &mut self.0 {
            let r = o.finished();
            if first.is_ok() {
                first = r;
            }
        }
        first
    }
}

/// Progress over the vehicles: a bar when `visible` (on a terminal), otherwise a plain line on
/// stderr every `WASHBOARD_PROGRESS_SECONDS` (10 s; [`ProgressMode`]) for the logs of batch jobs;
/// warnings go to stderr above the bar.
pub struct ProgressObserver {
    bar: indicatif::ProgressBar,
    name: String,
    /// Plain-line mode: the interval, the start and the last line's time.
    lines: Option<(Duration, Instant, Instant)>,
    total: usize,
}

impl ProgressObserver {
    /// A bar labelled `name`, drawn only when `visible`; plain lines otherwise.
    pub fn new(name: &str, visible: bool) -> Self {
        let bar = if visible {
            indicatif::ProgressBar::new(0)
        } else {
            indicatif::ProgressBar::hidden()
        };
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{msg} [{bar:40}] {pos}/{len} vehicles, eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar.set_message(name.to_string());
        let lines = match (visible, ProgressMode::detect()) {
            (false, ProgressMode::Lines { interval }) => {
                let now = Instant::now();
                Some((interval, now, now))
            }
            _ => None,
        };
        Self {
            bar,
            name: name.to_string(),
            lines,
            total: 0,
        }
    }
}

impl Observer for ProgressObserver {
    fn started(&mut self, done: usize, total: usize) {
        self.total = total;
        self.bar.set_length(total as u64);
        self.bar.set_position(done as u64);
    }

    fn passed(&mut self, state: &CampaignState) -> Result<(), Error> {
        self.bar.inc(1);
        if let Some((interval, start, last)) = &mut self.lines
            && last.elapsed() >= *interval
        {
            *last = Instant::now();
            eprintln!(
                "{}: {}/{} vehicles, {:.0} s",
                self.name,
                state.passes.len(),
                self.total,
                start.elapsed().as_secs_f64()
            );
        }
        Ok(())
    }

    fn warning(&mut self, message: &str) {
        self.bar.suspend(|| eprintln!("warning: {message}"));
    }

    fn finished(&mut self) -> Result<(), Error> {
        self.bar.finish_and_clear();
        Ok(())
    }
}
