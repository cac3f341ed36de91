//! Fills short runs of missing samples with a cubic through two valid samples on either side.

/// What filling did to one signal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct GapReport {
    pub filled_runs: usize,
    pub filled_samples: usize,
    /// Runs left missing because they were longer than allowed or had no valid samples on one side.
    pub left_runs: usize,
    pub left_samples: usize,
}

impl std::ops::AddAssign for GapReport {
    fn add_assign(&mut self, o: Self) {
        self.filled_runs += o.filled_runs;
        self.filled_samples += o.filled_samples;
        self.left_runs += o.left_runs;
        self.left_samples += o.left_samples;
    }
}

/// Lagrange polynomial through (xs, ys) evaluated at x.
fn lagrange(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let mut sum = 0.0;
    for i in 0..xs.len() {
        let mut term = ys[i];
        for j in 0..xs.len() {
            if i != j {
                term *= (x - xs[j]) / (xs[i] - xs[j]);
            }
        }
        sum += term;
    }
    sum
}

/// The first sample from `from` on that is not finite, or `values.len()`. Most columns have none, so the
/// samples are tested a block at a time, a test the compiler can do several lanes at once, and only a block
/// with a gap is searched sample by sample.
pub(super) fn next_missing(values: &[f64], from: usize) -> usize {
    let mut at = from.min(values.len());
    for block in values[at..].chunks(16) {
        if block.iter().fold(true, |all, v| all & v.is_finite()) {
            at += block.len();
        } else {
            return at + block.iter().take_while(|v| v.is_finite()).count();
        }
    }
    at
}

/// Whether any sample is not finite.
pub fn has_gaps(values: &[f64]) -> bool {
    next_missing(values, 0) < values.len()
}

/// Fills every interior run of at most `max_run` missing samples in place.
pub fn fill(values: &mut [f64], max_run: usize) -> GapReport {
    let mut report = GapReport::default();
    let n = values.len();
    let mut i = 0;
    loop {
        i = next_missing(values, i);
        if i >= n {
            break;
        }
        let start = i;
        while i < n && !values[i].is_finite() {
            i += 1;
        }
        let end = i; // first valid after the run, or n
        let run = end - start;
        let mut knots: Vec<usize> = Vec::with_capacity(4);
        for k in [start.checked_sub(2), start.checked_sub(1)]
            .into_iter()
            .flatten()
        {
            if values[k].is_finite() {
                knots.push(k);
            }
        }
        for k in [end, end + 1] {
            if k < n && values[k].is_finite() {
                knots.push(k);
            }
        }
        let before = knots.iter().any(|&k| k < start);
        let after = knots.iter().any(|&k| k >= end);
        if run > max_run || !before || !after {
            report.left_runs += 1;
            report.left_samples += run;
            continue;
        }
        let xs: Vec<f64> = knots.iter().map(|&k| k as f64).collect();
        let ys: Vec<f64> = knots.iter().map(|&k| values[k]).collect();
        for (k, v) in values.iter_mut().enumerate().take(end).skip(start) {
            *v = lagrange(&xs, &ys, k as f64);
        }
        report.filled_runs += 1;
        report.filled_samples += run;
    }
    report
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_next_missing_sample_is_found_across_block_edges() {
        let clean = vec![1.0; 40];
        assert_eq!(next_missing(&clean, 0), 40);
        assert_eq!(next_missing(&clean, 39), 40);
        assert_eq!(next_missing(&clean, 40), 40);
        assert_eq!(next_missing(&clean, 99), 40);
        assert_eq!(next_missing(&[], 0), 0);
        // Each position around the 16-sample blocks, from the start and from just before it.
        for at in [0, 1, 14, 15, 16, 17, 31, 32, 33, 39] {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut v = clean.clone();
                v[at] = bad;
                assert_eq!(next_missing(&v, 0), at, "{at} {bad}");
                assert_eq!(next_missing(&v, at.saturating_sub(1)), at, "{at} {bad}");
                assert_eq!(next_missing(&v, at + 1), 40, "past {at}");
            }
        }
        let mut two = clean.clone();
        (two[20], two[5]) = (f64::NAN, f64::NAN);
        assert_eq!(next_missing(&two, 6), 20);
    }

    #[test]
    fn a_short_gap_in_a_cubic_is_filled_exactly() {
        let f = |t: f64| 0.3 * t * t * t - t * t + 2.0 * t - 5.0;
        let mut v: Vec<f64> = (0..20).map(|i| f(i as f64)).collect();
        for x in &mut v[8..12] {
            *x = f64::NAN;
        }
        let report = fill(&mut v, 5);
        assert_eq!(
            report,
            GapReport {
                filled_runs: 1,
                filled_samples: 4,
                left_runs: 0,
                left_samples: 0
            }
        );
        for (i, x) in v.iter().enumerate() {
            assert!((x - f(i as f64)).abs() < 1e-9, "{i}: {x}");
        }
    }

    #[test]
    fn long_gaps_and_edge_gaps_stay_missing() {
        let mut v: Vec<f64> = (0..30).map(|i| i as f64).collect();
        for x in &mut v[10..21] {
            *x = f64::NAN;
        }
        v[0] = f64::NAN;
        let report = fill(&mut v, 10);
        assert_eq!(report.left_runs, 2);
        assert_eq!(report.left_samples, 12);
        assert!(v[15].is_nan() && v[0].is_nan());
    }
}
