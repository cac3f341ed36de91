//! Time normalisation: a repetition resampled to `points` equally spaced points from 0 to 100 %.

/// Linear interpolation of `x` (samples at 0, 1, …) at fractional index positions spanning `[from, to]`.
pub fn resample(x: &[f64], from: usize, to: usize, points: usize) -> Vec<f64> {
    let span = (to - from) as f64;
    (0..points)
        .map(|k| {
            let pos = from as f64 + span * k as f64 / (points - 1) as f64;
            let i = (pos.floor() as usize).min(to.saturating_sub(1)).max(from);
            let frac = pos - i as f64;
            if i + 1 > to {
                x[i]
            } else {
                x[i] + frac * (x[i + 1] - x[i])
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_hit_the_first_and_last_samples_and_lines_stay_lines() {
        let x: Vec<f64> = (0..50).map(|i| 2.0 * i as f64 + 1.0).collect();
        let r = resample(&x, 10, 30, 101);
        assert_eq!(r.len(), 101);
        assert!((r[0] - 21.0).abs() < 1e-12 && (r[100] - 61.0).abs() < 1e-12);
        assert!((r[50] - 41.0).abs() < 1e-12 && (r[33] - (21.0 + 40.0 * 0.33)).abs() < 1e-9);
    }
}
