//! Repetition segmentation on the driving coordinate, the validity rules, and the selection of the first N
//! valid reps.

use crate::plan::Validity;

/// Fraction of a rep's range above its start that marks movement onset and offset.
pub const ONSET_FRACTION: f64 = 0.02;
/// Fraction of the target range the driving angle must pass for a cycle to count as a rep at all.
pub const DETECTION_FRACTION: f64 = 0.25;

/// One detected repetition, in frame indices of the trial.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RepWindow {
    pub onset: usize,
    pub peak: usize,
    pub offset: usize,
    /// Driving angle at rest before the rep and at its top, rad.
    pub base: f64,
    pub top: f64,
}

fn argmax(x: &[f64], from: usize, to: usize) -> Option<usize> {
    (from..to)
        .filter(|&i| x[i].is_finite())
        .max_by(|&a, &b| x[a].total_cmp(&x[b]))
}

fn min_finite(x: &[f64], from: usize, to: usize) -> Option<f64> {
    x[from..to]
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .min_by(f64::total_cmp)
}

/// Finds the reps of `theta` (rad) for a target range `[start, top]` (rad).
pub fn segment(theta: &[f64], target: [f64; 2]) -> Vec<RepWindow> {
    let threshold = target[0] + DETECTION_FRACTION * (target[1] - target[0]);
    // Excursions above the threshold; a missing sample keeps the state it interrupts.
    let mut excursions: Vec<(usize, usize)> = Vec::new();
    let mut above_since: Option<usize> = None;
    for (i, v) in theta.iter().enumerate() {
        if !v.is_finite() {
            continue;
        }
        match (above_since, *v > threshold) {
            (None, true) => above_since = Some(i),
            (Some(s), false) => {
                excursions.push((s, i));
                above_since = None;
            }
            _ => {}
        }
    }
    // A trial that ends above the threshold has an unfinished rep: it is not counted.
    let mut reps = Vec::new();
    for (k, &(a, b)) in excursions.iter().enumerate() {
        let before_from = if k == 0 { 0 } else { excursions[k - 1].1 };
        let after_to = excursions.get(k + 1).map_or(theta.len(), |e| e.0);
        let (Some(peak), Some(base_before), Some(base_after)) = (
            argmax(theta, a, b),
            min_finite(theta, before_from, a),
            min_finite(theta, b, after_to),
        ) else {
            continue;
        };
        let top = theta[peak];
        let onset_level = base_before + ONSET_FRACTION * (top - base_before);
        let offset_level = base_after + ONSET_FRACTION * (top - base_after);
        let onset = (before_from..a)
            .rev()
            .find(|&i| theta[i] <= onset_level)
            .unwrap_or(before_from);
        let offset = (b..after_to)
            .find(|&i| theta[i] <= offset_level)
            .unwrap_or(after_to - 1);
        reps.push(RepWindow {
            onset,
            peak,
            offset,
            base: base_before,
            top,
        });
    }
    reps
}

/// A rep judged against the validity rules.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Judged {
    pub window: RepWindow,
    pub range_deg: f64,
    pub lift_s: f64,
    pub lower_s: f64,
    /// Every rule broken, in words; empty when valid.
    pub reasons: Vec<String>,
    pub used: bool,
}

impl Judged {
    pub fn valid(&self) -> bool {
        self.reasons.is_empty()
    }
}

/// Applies the rules. `complete(onset, offset)` tells whether every sample the rep needs is present.
pub fn judge(
    windows: &[RepWindow],
    target_deg: [f64; 2],
    rate_hz: f64,
    rules: &Validity,
    missing_in: impl Fn(usize, usize) -> usize,
) -> Vec<Judged> {
    let target_range = target_deg[1] - target_deg[0];
    windows
        .iter()
        .map(|w| {
            let range_deg = (w.top - w.base).to_degrees();
            let lift_s = (w.peak - w.onset) as f64 / rate_hz;
            let lower_s = (w.offset - w.peak) as f64 / rate_hz;
            let mut reasons = Vec::new();
            let missing = missing_in(w.onset, w.offset);
            if missing > 0 {
                reasons.push(format!(
                    "{missing} samples missing after filling gaps up to {} s",
                    rules.max_gap_s
                ));
            }
            if range_deg < rules.min_range_fraction * target_range {
                reasons.push(format!(
                    "range {range_deg:.1}° below {:.0} % of the {target_range}° target",
                    100.0 * rules.min_range_fraction
                ));
            }
            for (what, value, window) in [
                ("lift", lift_s, rules.lift_s),
                ("lower", lower_s, rules.lower_s),
            ] {
                if !(window[0]..=window[1]).contains(&value) {
                    reasons.push(format!(
                        "{what} {value:.2} s outside {}–{} s",
                        window[0], window[1]
                    ));
                }
            }
            Judged {
                window: *w,
                range_deg,
                lift_s,
                lower_s,
                reasons,
                used: false,
            }
        })
        .collect()
}

/// Marks the first `n` valid reps as used. Returns how many were found.
pub fn select_first_valid(reps: &mut [Judged], n: usize) -> usize {
    let mut taken = 0;
    for r in reps.iter_mut() {
        if taken < n && r.valid() {
            r.used = true;
            taken += 1;
        }
    }
    taken
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Raised-cosine reps of the given amplitudes and durations (s), 0.5 s rest, 100 Hz.
    fn trace(reps: &[(f64, f64)]) -> Vec<f64> {
        let mut x = vec![0.0; 50];
        for &(amp, dur) in reps {
            let n = (dur * 100.0) as usize;
            x.extend(
                (0..n).map(|i| {
                    amp * 0.5 * (1.0 - (std::f64::consts::TAU * i as f64 / n as f64).cos())
                }),
            );
            x.extend(vec![0.0; 50]);
        }
        x
    }

    fn rules() -> Validity {
        Validity {
            min_range_fraction: 0.8,
            lift_s: [0.6, 1.6],
            lower_s: [0.6, 1.6],
            max_gap_s: 0.1,
        }
    }

    #[test]
    fn finds_each_rep_and_falls_back_past_invalid_ones() {
        let full = std::f64::consts::FRAC_PI_2;
        let x = trace(&[
            (full, 2.0),
            (0.5 * full, 2.0),
            (full, 0.8),
            (full, 2.0),
            (full, 2.0),
        ]);
        let windows = segment(&x, [0.0, full]);
        assert_eq!(windows.len(), 5);
        let mut judged = judge(&windows, [0.0, 90.0], 100.0, &rules(), |_, _| 0);
        assert!(judged[0].valid());
        assert!(
            judged[1].reasons[0].contains("range 45.0°"),
            "{:?}",
            judged[1].reasons
        );
        assert!(
            judged[2].reasons.iter().any(|r| r.starts_with("lift")),
            "{:?}",
            judged[2].reasons
        );
        assert_eq!(select_first_valid(&mut judged, 3), 3);
        let used: Vec<usize> = judged
            .iter()
            .enumerate()
            .filter(|(_, r)| r.used)
            .map(|(i, _)| i + 1)
            .collect();
        assert_eq!(used, vec![1, 4, 5]);
        // A raised cosine over 2 s reaches 2 % of its range 0.09 s in: lift is 1 s less that.
        let lift = judged[0].lift_s;
        assert!(
            (lift - (1.0 - (1.0 - 2.0 * 0.02f64).acos() / std::f64::consts::TAU * 2.0)).abs()
                < 0.011,
            "{lift}"
        );
    }

    #[test]
    fn a_rep_with_missing_samples_is_rejected_with_the_count() {
        let full = std::f64::consts::FRAC_PI_2;
        let windows = segment(&trace(&[(full, 2.0)]), [0.0, full]);
        let judged = judge(&windows, [0.0, 90.0], 100.0, &rules(), |_, _| 30);
        assert!(
            judged[0].reasons[0].starts_with("30 samples missing"),
            "{:?}",
            judged[0].reasons
        );
    }
}
