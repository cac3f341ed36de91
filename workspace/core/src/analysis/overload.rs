//! The overload check: every detected rep against each of its subject's rules. A rep is flagged by each rule it
//! passes, valid or not: a rep too fast to count is still a rep the joint had to bear.

use serde::Serialize;

use super::settings::{Joint, Measure, Rule};
use crate::plan::Study;
use crate::trial::{RepRecord, TrialOutcome};

/// One rule applied to one rep.
#[derive(Clone, Debug, Serialize)]
pub struct Check {
    pub trial: u32,
    pub rep: u32,
    pub valid: bool,
    pub used: bool,
    /// The protocol field of the rule, e.g. `peak_torque_nm`.
    pub rule: &'static str,
    /// What was measured, in words: "peak shoulder torque".
    pub measure: String,
    pub value: f64,
    pub limit: f64,
    pub unit: &'static str,
    pub basis: String,
    pub flagged: bool,
}

/// The measured value of `measure` in `rep`, with its unit and name.
pub fn measured(measure: Measure, rep: &RepRecord, driven: &str) -> (f64, &'static str, String) {
    match measure {
        Measure::PeakTorque(joint) => {
            let v = match joint {
                Joint::Shoulder => rep.peak_shoulder_nm,
                Joint::Elbow => rep.peak_elbow_nm,
            };
            (v.abs(), "N·m", format!("peak {} torque", joint.name()))
        }
        Measure::InertialShare => (
            (rep.peak_inertial / rep.peak_torque).abs(),
            "",
            format!("inertial share of peak {driven} torque"),
        ),
        Measure::PeakVelocity => (
            rep.peak_velocity_deg_s.abs(),
            "deg/s",
            "peak angular velocity".into(),
        ),
    }
}

/// Every rule of the trial's subject against every rep of the trial.
pub fn check(study: &Study, outcome: &TrialOutcome) -> Vec<Check> {
    let Some(overload) = &study.overload else {
        return Vec::new();
    };
    let subject = study.trials[outcome.trial].subject;
    let rules: &[Rule] = overload.rules.get(subject).map_or(&[], Vec::as_slice);
    let mut out = Vec::new();
    for rep in &outcome.reps {
        for rule in rules {
            let (value, unit, measure) = measured(rule.measure, rep, &outcome.driven_joint);
            out.push(Check {
                trial: outcome.trial as u32,
                rep: rep.number,
                valid: rep.judged.valid(),
                used: rep.judged.used,
                rule: rule.field,
                measure,
                value,
                limit: rule.limit,
                unit,
                basis: rule.basis.clone(),
                // A rep with missing samples (an invalid one) is measured on the samples it has; NaN, a rep
                // with none, is reported with its value and not flagged.
                flagged: value > rule.limit,
            });
        }
    }
    out
}
