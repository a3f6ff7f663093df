//! Progress of a sweep: a bar on a terminal, a plain line every few seconds otherwise (the log of
//! a batch job), nothing when quiet.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Instant;

pub use washboard_campaign::progress::ProgressMode;

/// Counts finished and failed cases; shared by the worker threads.
pub struct Tracker {
    total: usize,
    done: AtomicUsize,
    failed: AtomicUsize,
    bar: Option<indicatif::ProgressBar>,
}

impl Tracker {
    /// One case finished (`ok` false: it failed).
    pub fn finished(&self, ok: bool) {
        self.done.fetch_add(1, Ordering::Relaxed);
        if !ok {
            self.failed.fetch_add(1, Ordering::Relaxed);
        }
        if let Some(bar) = &self.bar {
            bar.inc(1);
            let failed = self.failed.load(Ordering::Relaxed);
            if failed > 0 {
                bar.set_message(format!("sweep ({failed} failed)"));
            }
        }
    }

    fn line(&self, start: Instant) -> String {
        format!(
            "sweep: {}/{} cases run ({} failed), {:.0} s",
            self.done.load(Ordering::Relaxed),
            self.total,
            self.failed.load(Ordering::Relaxed),
            start.elapsed().as_secs_f64()
        )
    }
}

/// Runs `work` with a tracker of `total` cases, showing progress as `mode` says.
pub fn with_progress<R>(mode: ProgressMode, total: usize, work: impl FnOnce(&Tracker) -> R) -> R {
    let bar = (mode == ProgressMode::Bar).then(|| {
        let bar = indicatif::ProgressBar::new(total as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{msg} [{bar:40}] {pos}/{len} cases, eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar.set_message("sweep");
        bar
    });
    let tracker = Tracker {
        total,
        done: AtomicUsize::new(0),
        failed: AtomicUsize::new(0),
        bar,
    };
    let start = Instant::now();
    let result = match mode {
        ProgressMode::Lines { interval } => std::thread::scope(|scope| {
            let (stop, stopped) = mpsc::channel::<()>();
            let tracker = &tracker;
            eprintln!("{}", tracker.line(start));
            scope.spawn(move || {
                // Disconnected (the work is done) or a stop message ends the loop.
                while let Err(mpsc::RecvTimeoutError::Timeout) = stopped.recv_timeout(interval) {
                    eprintln!("{}", tracker.line(start));
                }
            });
            let result = work(tracker);
            drop(stop);
            result
        }),
        _ => work(&tracker),
    };
    if let Some(bar) = &tracker.bar {
        bar.finish_and_clear();
    }
    if let ProgressMode::Lines { .. } = mode {
        eprintln!("{}", tracker.line(start));
    }
    result
}
