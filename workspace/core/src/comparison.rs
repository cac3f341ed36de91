//! How alike two torque curves are: the measures the field uses to call patterns "nearly equivalent".
//!
//! Each takes two curves sampled at the same normalised instants (0-100 % of the repetition). Samples where
//! either curve is missing are left out of all of them.

fn paired(a: &[f64], b: &[f64]) -> Vec<(f64, f64)> {
    a.iter()
        .zip(b)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(x, y)| (*x, *y))
        .collect()
}

/// Root mean square of `b − a`.
pub fn rms_difference(a: &[f64], b: &[f64]) -> f64 {
    let p = paired(a, b);
    if p.is_empty() {
        return f64::NAN;
    }
    (p.iter().map(|(x, y)| (y - x).powi(2)).sum::<f64>() / p.len() as f64).sqrt()
}

/// Pearson's r. Blind to offset and scale, so it measures the shape alone.
pub fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let p = paired(a, b);
    let n = p.len() as f64;
    if p.len() < 2 {
        return f64::NAN;
    }
    let (ma, mb) = (
        p.iter().map(|v| v.0).sum::<f64>() / n,
        p.iter().map(|v| v.1).sum::<f64>() / n,
    );
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in &p {
        sab += (x - ma) * (y - mb);
        saa += (x - ma).powi(2);
        sbb += (y - mb).powi(2);
    }
    sab / (saa * sbb).sqrt()
}

/// The coefficient of multiple correlation of Kadaba et al. (1989), for G curves of T samples:
/// CMC² = 1 − [Σ_g Σ_t (Y_gt − Ȳ_t)² / (T(G − 1))] / [Σ_g Σ_t (Y_gt − Ȳ)² / (TG − 1)].
/// Unlike r it also penalises offset and scale differences, so 1 means the same curve. When the spread between
/// curves exceeds the spread over time the square root is undefined and the result is NaN.
pub fn cmc(curves: &[&[f64]]) -> f64 {
    let g = curves.len();
    let t = curves.iter().map(|c| c.len()).min().unwrap_or(0);
    let complete: Vec<usize> = (0..t)
        .filter(|&i| curves.iter().all(|c| c[i].is_finite()))
        .collect();
    if g < 2 || complete.len() < 2 {
        return f64::NAN;
    }
    let tn = complete.len() as f64;
    let gn = g as f64;
    let grand = complete
        .iter()
        .map(|&i| curves.iter().map(|c| c[i]).sum::<f64>())
        .sum::<f64>()
        / (tn * gn);
    let (mut within, mut total) = (0.0, 0.0);
    for &i in &complete {
        let mean_t = curves.iter().map(|c| c[i]).sum::<f64>() / gn;
        for c in curves {
            within += (c[i] - mean_t).powi(2);
            total += (c[i] - grand).powi(2);
        }
    }
    let ratio = (within / (tn * (gn - 1.0))) / (total / (tn * gn - 1.0));
    if ratio <= 1.0 {
        (1.0 - ratio).sqrt()
    } else {
        f64::NAN
    }
}

/// The largest magnitude, with its sign.
pub fn signed_peak(values: &[f64]) -> f64 {
    values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(
            0.0,
            |best: f64, v| if v.abs() > best.abs() { v } else { best },
        )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bell() -> Vec<f64> {
        (0..101)
            .map(|i| (std::f64::consts::PI * i as f64 / 100.0).sin())
            .collect()
    }

    #[test]
    fn identical_curves_agree_perfectly() {
        let a = bell();
        assert!((pearson(&a, &a) - 1.0).abs() < 1e-12);
        assert!((cmc(&[&a, &a]) - 1.0).abs() < 1e-12);
        assert_eq!(rms_difference(&a, &a), 0.0);
    }

    #[test]
    fn a_constant_shift_keeps_r_but_lowers_the_cmc_by_its_closed_form() {
        // Two curves y and y + c: the within-instant variance is c²/2; the total is (2S + T c²/2)/(2T − 1),
        // S the sum of squares of y about its mean, so CMC² = 1 − (c²/2)(2T − 1)/(2S + T c²/2).
        let a = bell();
        let c = 0.3;
        let b: Vec<f64> = a.iter().map(|v| v + c).collect();
        let t = a.len() as f64;
        let mean = a.iter().sum::<f64>() / t;
        let s: f64 = a.iter().map(|v| (v - mean).powi(2)).sum();
        let expected = (1.0 - (c * c / 2.0) * (2.0 * t - 1.0) / (2.0 * s + t * c * c / 2.0)).sqrt();
        assert!((pearson(&a, &b) - 1.0).abs() < 1e-12);
        assert!(
            (cmc(&[&a, &b]) - expected).abs() < 1e-12,
            "{}",
            cmc(&[&a, &b])
        );
        assert!((rms_difference(&a, &b) - c).abs() < 1e-12);
    }

    #[test]
    fn opposite_shapes_correlate_negatively_and_have_no_cmc() {
        let a = bell();
        let b: Vec<f64> = a.iter().map(|v| -v).collect();
        assert!((pearson(&a, &b) + 1.0).abs() < 1e-12);
        assert!(cmc(&[&a, &b]).is_nan());
    }

    #[test]
    fn missing_samples_are_left_out() {
        let mut a = bell();
        let b = a.clone();
        a[10] = f64::NAN;
        assert!((pearson(&a, &b) - 1.0).abs() < 1e-12);
        assert!((cmc(&[&a, &b]) - 1.0).abs() < 1e-12);
        assert_eq!(signed_peak(&[1.0, -3.0, f64::NAN, 2.0]), -3.0);
    }
}
