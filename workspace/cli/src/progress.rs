//! The progress bar of a run: trials done, rate and time left, on a terminal only.

use std::io::IsTerminal;

/// Runs this short finish before a bar would be read.
const HANDFUL: usize = 8;

pub struct Bar(Option<indicatif::ProgressBar>);

/// A bar for `total` trials, or none: for a handful of trials, with `--quiet`, or when standard error is not a
/// terminal (a log file or a CI job would fill with redraws).
pub fn bar(total: usize, quiet: bool) -> Bar {
    if quiet || total <= HANDFUL || !std::io::stderr().is_terminal() {
        return Bar(None);
    }
    let bar = indicatif::ProgressBar::new(total as u64);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{bar:32} {pos}/{len} trials · {rate} · {eta} left")
    {
        // Whole trials per second: the default's four decimals are noise.
        bar.set_style(style.with_key(
            "rate",
            |state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{:.0} trials/s", state.per_sec());
            },
        ));
    }
    Bar(Some(bar))
}

impl Bar {
    pub fn inc(&self) {
        if let Some(b) = &self.0 {
            b.inc(1);
        }
    }

    pub fn finish(&self) {
        if let Some(b) = &self.0 {
            b.finish_and_clear();
        }
    }
}
