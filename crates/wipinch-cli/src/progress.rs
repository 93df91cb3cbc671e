//! A progress bar for the libraries' long studies (`wipinch_sim::sweep::Progress`): on a
//! terminal's stderr, nothing on anything else.

use indicatif::{ProgressBar, ProgressState, ProgressStyle};
use std::io::IsTerminal;

/// The ETA is shown from this share of the trials on: before it, too few have ended to tell
/// the pace (they end a chunk per thread at a time).
const ETA_AFTER: f64 = 0.02;
/// How often the bar redraws while no trial ends (its elapsed time keeps moving).
const TICK: std::time::Duration = std::time::Duration::from_millis(250);

/// A bar that counts trials.
#[derive(Debug)]
pub(crate) struct Bar {
    bar: ProgressBar,
    what: &'static str,
}

impl Bar {
    /// A bar labelled `what` (e.g. `experiments`), hidden unless stderr is a terminal.
    pub(crate) fn new(what: &'static str) -> Self {
        let bar = if std::io::stderr().is_terminal() {
            ProgressBar::new(0)
        } else {
            ProgressBar::hidden()
        };
        Self { bar, what }
    }
}

/// The time left if the rest goes at the pace so far. (indicatif's own `{eta}` weighs the
/// latest steps and said 12 minutes for a 61 s sweep after its first chunk.)
fn linear_eta(state: &ProgressState, w: &mut dyn std::fmt::Write) {
    let (done, len) = (state.pos() as f64, state.len().unwrap_or(0) as f64);
    if len <= 0.0 || done < (ETA_AFTER * len).max(1.0) {
        let _ = w.write_str("…");
        return;
    }
    let _ = match state.elapsed().as_secs_f64() * (len - done) / done {
        s if s < 90.0 => write!(w, "{s:.0} s"),
        s if s < 5400.0 => write!(w, "{:.0} min", s / 60.0),
        s => write!(w, "{:.1} h", s / 3600.0),
    };
}

impl wipinch_sim::sweep::Progress for Bar {
    fn start(&mut self, trials: usize) {
        self.bar.set_length(trials as u64);
        self.bar.set_position(0);
        if let Ok(style) = ProgressStyle::with_template(
            "{msg} {pos}/{len} trials [{bar:30}] {elapsed} elapsed, {linear_eta} left",
        ) {
            self.bar.set_style(style.with_key("linear_eta", linear_eta).progress_chars("=> "));
        }
        self.bar.set_message(self.what);
        self.bar.enable_steady_tick(TICK);
    }

    fn trial_done(&mut self) {
        self.bar.inc(1);
    }
}

impl Drop for Bar {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}
