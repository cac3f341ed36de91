//! Simulated capture source plugin: the paper's eight markers for minimum-jerk repetitions, with rep-to-rep
//! variability, marker noise and short gaps, reproducible from a per-trial seed. It also returns the noise-free
//! kinematics it generated (`truth.*` columns) so the pipeline's recovery error can be measured.

use armbench_plugin_api::{CaptureRequest, PluginError, Source, Table};
use serde::Deserialize;

mod markers;
mod motion;
mod rng;

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Standard deviation of Gaussian noise on every marker coordinate, mm.
    #[serde(default = "defaults::noise_mm")]
    pub noise_mm: f64,
    /// Standard deviation of each rep's range, as a fraction of the target range.
    #[serde(default = "defaults::range_variability")]
    pub range_variability: f64,
    /// Standard deviation of each rep's lift and lower durations, as a fraction of the target.
    #[serde(default = "defaults::tempo_variability")]
    pub tempo_variability: f64,
    /// Rest at the start position between reps, s.
    #[serde(default = "defaults::rest_s")]
    pub rest_s: f64,
    /// Pause at the top of each rep, between lift and lower, s.
    #[serde(default)]
    pub hold_s: f64,
    /// Still time before the first and after the last rep, s.
    #[serde(default = "defaults::lead_s")]
    pub lead_s: f64,
    /// Number of short marker gaps per trial.
    #[serde(default = "defaults::gaps")]
    pub gaps: u32,
    /// Shortest and longest short gap, frames.
    #[serde(default = "defaults::gap_frames")]
    pub gap_frames: [u32; 2],
    /// Reps made to fail a validity rule, so that selection falls back to later reps.
    #[serde(default)]
    pub failing_reps: Vec<FailingRep>,
    /// Shoulder centre (RSHO) in the lab frame, m; the subject faces +y, z is up.
    #[serde(default = "defaults::shoulder_m")]
    pub shoulder_m: [f64; 3],
    /// The movement to simulate in place of the exercise's own, for an exercise plugin whose movement names
    /// this source does not know (`bent_arm_front_raise` simulated as a `front_raise` with `elbow_deg: 90`).
    #[serde(default)]
    pub simulate_as: Option<String>,
    /// The elbow's flexion held through a raise, degrees: θ_f = θ_u + elbow_deg. 0 is the straight arm of the
    /// paper's raises. A curl moves the elbow itself and refuses it.
    #[serde(default)]
    pub elbow_deg: f64,
}

/// The movements this source can simulate.
pub const MOVEMENTS: [&str; 3] = ["lateral_raise", "front_raise", "curl"];

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FailingRep {
    /// 1-based repetition number.
    pub rep: u32,
    pub kind: FailureKind,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FailureKind {
    /// Half the target range.
    ShortRange,
    /// Lift and lower in 0.4 of the target time each.
    TooFast,
    /// A 0.3 s gap in the elbow markers at the top of the lift: too long to fill.
    LongGap,
    /// A rep that still counts but loads the joint harder: lift and lower in 0.75 of the target time each,
    /// free of the tempo variability, so it stays inside the default validity windows (about 0.65 s from 2 %
    /// of the range to the top) while its peak velocity rises by 1/0.75, its inertial torque by 1/0.75² and
    /// its jerk by 1/0.75³ (2.4 times). It is what the overload check is there to catch.
    Jerky,
}

mod defaults {
    pub fn noise_mm() -> f64 {
        0.5
    }
    pub fn range_variability() -> f64 {
        0.03
    }
    pub fn tempo_variability() -> f64 {
        0.04
    }
    pub fn rest_s() -> f64 {
        0.5
    }
    pub fn lead_s() -> f64 {
        0.8
    }
    pub fn gaps() -> u32 {
        2
    }
    pub fn gap_frames() -> [u32; 2] {
        [2, 8]
    }
    pub fn shoulder_m() -> [f64; 3] {
        [0.2, 0.0, 1.4]
    }
}

impl Config {
    fn check(&self) -> Result<(), PluginError> {
        let non_negative = [
            ("noise_mm", self.noise_mm),
            ("range_variability", self.range_variability),
            ("tempo_variability", self.tempo_variability),
            ("rest_s", self.rest_s),
            ("hold_s", self.hold_s),
            ("lead_s", self.lead_s),
        ];
        for (name, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(PluginError(format!(
                    "{name}: expected a non-negative number, found {value}"
                )));
            }
        }
        if self.range_variability > 0.3 || self.tempo_variability > 0.3 {
            return Err(PluginError(
                "range_variability and tempo_variability: expected at most 0.3".into(),
            ));
        }
        if self.gap_frames[0] == 0 || self.gap_frames[0] > self.gap_frames[1] {
            return Err(PluginError(format!(
                "gap_frames: expected [shortest, longest] with 1 <= shortest <= longest, found {:?}",
                self.gap_frames
            )));
        }
        if let Some(name) = &self.simulate_as
            && !MOVEMENTS.contains(&name.as_str())
        {
            return Err(PluginError(format!(
                "simulate_as: expected one of `lateral_raise`, `front_raise`, `curl`, found `{name}`"
            )));
        }
        // Past 150° the forearm would pass through the upper arm.
        if !(self.elbow_deg.is_finite() && (0.0..=150.0).contains(&self.elbow_deg)) {
            return Err(PluginError(format!(
                "elbow_deg: expected 0 to 150 degrees of elbow flexion, found {}",
                self.elbow_deg
            )));
        }
        if let Some(bad) = self.failing_reps.iter().find(|f| f.rep == 0) {
            return Err(PluginError(format!(
                "failing_reps: rep numbers start at 1, found {}",
                bad.rep
            )));
        }
        Ok(())
    }
}

pub struct SimulatedCapture {
    config: Config,
}

impl Source for SimulatedCapture {
    const NAME: &'static str = "simulated-capture";
    const VERSION: &'static str = env!("CARGO_PKG_VERSION");

    fn new(config: &serde_json::Value) -> Result<Self, PluginError> {
        let config: Config = serde_json::from_value(config.clone())?;
        config.check()?;
        Ok(SimulatedCapture { config })
    }

    fn capture(&mut self, request: &CaptureRequest) -> Result<Table, PluginError> {
        if let Some(bad) = self
            .config
            .failing_reps
            .iter()
            .find(|f| f.rep > request.repetitions)
        {
            return Err(PluginError(format!(
                "failing_reps: rep {} does not exist, the trial has {} reps",
                bad.rep, request.repetitions
            )));
        }
        let movement = self
            .config
            .simulate_as
            .as_deref()
            .unwrap_or(&request.movement);
        let mut rng = rng::SplitMix::new(request.seed);
        let plan = motion::plan(&self.config, request, movement, &mut rng)?;
        let kinematics = motion::sample(&plan, request.rate_hz);
        let mut table = markers::place(&self.config, request, movement, &kinematics, &mut rng)?;
        markers::punch_gaps(&self.config, &plan, request.rate_hz, &mut table, &mut rng);
        for (name, values) in kinematics.truth_columns() {
            table.push(name, values);
        }
        table.meta = serde_json::json!({
            "rate_hz": request.rate_hz,
            "units": "m",
            "generator": "simulated-capture",
            "reps": plan.reps.iter().map(|r| serde_json::json!({
                "start_s": r.start, "peak_s": r.start + r.lift, "end_s": r.start + r.lift + r.hold + r.lower,
                "range_deg": r.amplitude.to_degrees(),
            })).collect::<Vec<_>>(),
        });
        Ok(table)
    }
}

armbench_plugin_api::export_plugin!(source: SimulatedCapture);

#[cfg(test)]
mod tests;
