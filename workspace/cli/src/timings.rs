//! `--timings`: where a run's wall time went, stage by stage, on standard error. It is how BENCHMARKS.md's
//! per-stage figures for whole runs were taken, and how a user finds what a slow study spends its time on.

use std::sync::Mutex;
use std::time::{Duration, Instant};

pub struct Timings {
    on: bool,
    state: Mutex<(Instant, Vec<(&'static str, Duration)>)>,
}

impl Timings {
    pub fn new(on: bool, started: Instant) -> Timings {
        Timings {
            on,
            state: Mutex::new((started, Vec::new())),
        }
    }

    /// Closes the stage that ran since the previous mark (or the start) under `stage`.
    pub fn mark(&self, stage: &'static str) {
        if !self.on {
            return;
        }
        let mut state = self.state.lock().unwrap_or_else(|e| e.into_inner());
        let now = Instant::now();
        let took = now - state.0;
        state.0 = now;
        state.1.push((stage, took));
    }

    pub fn print(&self) {
        if !self.on {
            return;
        }
        let state = self.state.lock().unwrap_or_else(|e| e.into_inner());
        let total: Duration = state.1.iter().map(|(_, d)| *d).sum();
        errln!("timings (wall, ms):");
        for (stage, took) in &state.1 {
            errln!("  {:>8.1}  {stage}", took.as_secs_f64() * 1e3);
        }
        errln!("  {:>8.1}  total", total.as_secs_f64() * 1e3);
    }
}
