//! The progress bar of a long render (indicatif), on standard error.
//!
//! Shown only when the `cardray` command asks for it ([`show_on_terminal`], which `render`
//! calls unless `--quiet`) and standard error is a terminal: a log or a batch job's output
//! gets the closing summary line alone, and the library's other callers (charts, tests,
//! analyze) never draw one.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

static ENABLED: AtomicBool = AtomicBool::new(false);

/// Lets renders draw a progress bar from now on, when standard error is a terminal.
pub fn show_on_terminal(show: bool) {
    ENABLED.store(show, Ordering::Relaxed);
}

/// Rows done, camera rays a second and the time left, for one render.
#[derive(Debug)]
pub struct Progress {
    bar: Option<ProgressBar>,
    started: Instant,
    rays: u64,
    shown: Instant,
}

impl Progress {
    /// A bar for `rows` rows (hidden unless enabled and standard error is a terminal).
    pub fn new(rows: u32) -> Self {
        let bar = (ENABLED.load(Ordering::Relaxed) && std::io::stderr().is_terminal()).then(|| {
            let bar = ProgressBar::with_draw_target(
                Some(u64::from(rows)),
                ProgressDrawTarget::stderr_with_hz(4),
            );
            bar.set_style(
                ProgressStyle::with_template(
                    "{elapsed:>4} [{wide_bar}] {pos}/{len} rows, {msg}, {eta} left",
                )
                .expect("a valid progress template")
                .progress_chars("=> "),
            );
            bar
        });
        let now = Instant::now();
        Self {
            bar,
            started: now,
            rays: 0,
            shown: now,
        }
    }

    /// One more row, which took `rays` camera rays.
    pub fn row(&mut self, rays: u64) {
        self.rays += rays;
        let Some(bar) = &self.bar else { return };
        bar.inc(1);
        let now = Instant::now();
        if now.duration_since(self.shown) >= Duration::from_millis(250) {
            self.shown = now;
            let seconds = now.duration_since(self.started).as_secs_f64().max(1e-9);
            bar.set_message(format!("{} camera rays/s", si(self.rays as f64 / seconds)));
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// `12.3 M`: a rate with an SI prefix.
fn si(x: f64) -> String {
    match x {
        x if x >= 1e9 => format!("{:.2} G", x / 1e9),
        x if x >= 1e6 => format!("{:.2} M", x / 1e6),
        x if x >= 1e3 => format!("{:.1} k", x / 1e3),
        x => format!("{x:.0}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_read_well() {
        assert_eq!(si(12.0), "12");
        assert_eq!(si(12_345.0), "12.3 k");
        assert_eq!(si(3_456_789.0), "3.46 M");
        assert_eq!(si(2.5e9), "2.50 G");
    }

    #[test]
    fn hidden_unless_enabled() {
        // Tests never enable it, so no bar is drawn whatever standard error is.
        let mut p = Progress::new(3);
        p.row(10);
        assert!(p.bar.is_none());
        assert_eq!(p.rays, 10);
    }
}
