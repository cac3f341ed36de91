//! The paired SPM{t}: one t value per node from the paired differences of two sets of curves.

use crate::error::SpmError;

/// The t field of a paired test, with what the inference needs from it.
#[derive(Clone, Debug, PartialEq)]
pub struct TField {
    /// t(q) = d̄(q) / (s(q) / √n) at each node.
    pub t: Vec<f64>,
    /// d̄(q), the mean of the differences a − b.
    pub mean: Vec<f64>,
    /// s(q), the sample standard deviation of the differences (divisor n − 1).
    pub sd: Vec<f64>,
    /// ν = n − 1.
    pub df: f64,
    /// rᵢ(q) = dᵢ(q) − d̄(q), one row per pair, kept for the smoothness estimate.
    pub residuals: Vec<Vec<f64>>,
}

/// The paired t field of curves `a[i]` against `b[i]`, with differences dᵢ = a[i] − b[i].
///
/// Needs n ≥ 2 pairs of equally long, finite curves with at least two nodes, and differences that vary across
/// pairs at every node: where they do not, t is 0/0 or ±∞ and says nothing.
pub fn paired_t_field(a: &[Vec<f64>], b: &[Vec<f64>]) -> Result<TField, SpmError> {
    let differences = paired_differences(a, b)?;
    let n = differences.len();
    let nodes = differences[0].len();
    let mut mean = vec![0.0; nodes];
    let mut sd = vec![0.0; nodes];
    let mut t = vec![0.0; nodes];
    let mut residuals = vec![vec![0.0; nodes]; n];
    for q in 0..nodes {
        // Two passes (mean, then squared deviations) rather than Σd² − n d̄², which cancels catastrophically
        // when the shift is large against the spread.
        let m = differences.iter().map(|d| d[q]).sum::<f64>() / n as f64;
        let mut squares = 0.0;
        let mut largest = 0.0f64;
        for (d, r) in differences.iter().zip(residuals.iter_mut()) {
            r[q] = d[q] - m;
            squares += r[q] * r[q];
            largest = largest.max(d[q].abs());
        }
        let s = (squares / (n - 1) as f64).sqrt();
        // Equal differences leave a spread of rounding only (a few ulps of their size): that is zero variance.
        if s <= 16.0 * f64::EPSILON * largest || s == 0.0 {
            return Err(SpmError::ZeroVariance { node: q });
        }
        mean[q] = m;
        sd[q] = s;
        t[q] = m / (s / (n as f64).sqrt());
    }
    Ok(TField {
        t,
        mean,
        sd,
        df: (n - 1) as f64,
        residuals,
    })
}

/// The validated differences a[i] − b[i].
fn paired_differences(a: &[Vec<f64>], b: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, SpmError> {
    if a.len() != b.len() {
        return Err(SpmError::CurveCountMismatch {
            a: a.len(),
            b: b.len(),
        });
    }
    if a.len() < 2 {
        return Err(SpmError::TooFewCurves {
            needed: 2,
            found: a.len(),
        });
    }
    let nodes = a[0].len();
    if nodes < 2 {
        return Err(SpmError::TooFewNodes { found: nodes });
    }
    for (set, curves) in [("a", a), ("b", b)] {
        for (curve, values) in curves.iter().enumerate() {
            if values.len() != nodes {
                return Err(SpmError::NodeCountMismatch {
                    set,
                    curve,
                    expected: nodes,
                    found: values.len(),
                });
            }
            if let Some((node, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(SpmError::NonFinite {
                    set,
                    curve,
                    node,
                    value,
                });
            }
        }
    }
    Ok(a.iter()
        .zip(b)
        .map(|(x, y)| x.iter().zip(y).map(|(p, q)| p - q).collect())
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Differences c − δ, c + δ, c − δ, … over n pairs (n even): mean c, Σ(d − c)² = nδ², s = δ √(n/(n−1)),
    /// so t = c √n / s = c √(n−1) / δ.
    #[test]
    fn alternating_differences_give_the_closed_form_t() -> Result<(), SpmError> {
        let (n, nodes, delta) = (6, 11, 0.5);
        let shift = |q: usize| 0.2 + 0.1 * q as f64;
        let b: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..nodes).map(|q| (i * q) as f64 * 0.25).collect())
            .collect();
        let a: Vec<Vec<f64>> = b
            .iter()
            .enumerate()
            .map(|(i, row)| {
                let sign = if i % 2 == 0 { -1.0 } else { 1.0 };
                row.iter()
                    .enumerate()
                    .map(|(q, v)| v + shift(q) + sign * delta)
                    .collect()
            })
            .collect();
        let field = paired_t_field(&a, &b)?;
        assert_eq!(field.df, 5.0);
        for q in 0..nodes {
            let expected = shift(q) * ((n - 1) as f64).sqrt() / delta;
            assert!(
                (field.t[q] - expected).abs() < 1e-12 * expected,
                "node {q}: {} vs {expected}",
                field.t[q]
            );
            assert!((field.sd[q] - delta * (6.0f64 / 5.0).sqrt()).abs() < 1e-12);
            assert!((field.mean[q] - shift(q)).abs() < 1e-12);
        }
        Ok(())
    }

    #[test]
    fn hand_computed_three_pairs() -> Result<(), SpmError> {
        // Differences {1, 2, 6}: mean 3, deviations −2, −1, 3, s² = 14/2 = 7, t = 3 / (√7/√3) = 3√3/√7.
        let a = vec![vec![1.0, 0.0], vec![2.0, 0.0], vec![6.0, 1.0]];
        let b = vec![vec![0.0, 1.0], vec![0.0, 1.0], vec![0.0, 1.0]];
        let field = paired_t_field(&a, &b)?;
        let expected = 3.0 * 3f64.sqrt() / 7f64.sqrt();
        assert!((field.t[0] - expected).abs() < 1e-14);
        // Node 1: differences {−1, −1, 0}: mean −⅔, s² = (1/9 + 1/9 + 4/9)/2 = ⅓, t = −⅔ / (√⅓/√3) = −2.
        assert!((field.t[1] + 2.0).abs() < 1e-14);
        assert_eq!(field.residuals[2], vec![3.0, 2.0 / 3.0]);
        Ok(())
    }

    fn check_rejects(a: Vec<Vec<f64>>, b: Vec<Vec<f64>>, expected: SpmError) {
        match paired_t_field(&a, &b) {
            Err(found) => assert_eq!(found, expected),
            Ok(_) => panic!("expected {expected}, found a field"),
        }
    }

    #[test]
    fn rejects_bad_input() {
        let ok = || vec![vec![1.0, 2.0, 3.0], vec![2.0, 2.5, 3.5]];
        let zeros = || vec![vec![0.0; 3], vec![0.0; 3]];
        check_rejects(
            vec![vec![1.0, 2.0]],
            vec![vec![0.0, 0.0]],
            SpmError::TooFewCurves {
                needed: 2,
                found: 1,
            },
        );
        check_rejects(
            vec![],
            vec![],
            SpmError::TooFewCurves {
                needed: 2,
                found: 0,
            },
        );
        check_rejects(
            ok(),
            vec![vec![0.0; 3]],
            SpmError::CurveCountMismatch { a: 2, b: 1 },
        );
        check_rejects(
            vec![vec![1.0], vec![2.0]],
            vec![vec![0.0], vec![0.0]],
            SpmError::TooFewNodes { found: 1 },
        );
        check_rejects(
            ok(),
            vec![vec![0.0; 3], vec![0.0; 4]],
            SpmError::NodeCountMismatch {
                set: "b",
                curve: 1,
                expected: 3,
                found: 4,
            },
        );
        check_rejects(
            vec![vec![1.0, 2.0, 3.0], vec![1.0, 2.0]],
            zeros(),
            SpmError::NodeCountMismatch {
                set: "a",
                curve: 1,
                expected: 3,
                found: 2,
            },
        );
        check_rejects(
            vec![vec![1.0, f64::INFINITY, 3.0], vec![2.0, 2.5, 3.5]],
            zeros(),
            SpmError::NonFinite {
                set: "a",
                curve: 0,
                node: 1,
                value: f64::INFINITY,
            },
        );
        // Node 1 has differences {2, 2}.
        check_rejects(
            ok(),
            vec![vec![0.0; 3], vec![0.0, 0.5, 0.0]],
            SpmError::ZeroVariance { node: 1 },
        );
        // Differences {0.1 + 0.2, 0.3} differ by one ulp only: still no variance worth the name.
        check_rejects(
            vec![vec![0.1 + 0.2, 1.0], vec![0.3, 2.0]],
            vec![vec![0.0, 0.0], vec![0.0, 0.0]],
            SpmError::ZeroVariance { node: 0 },
        );
    }

    #[test]
    fn nan_is_reported_with_its_place() {
        let a = vec![vec![1.0, 2.0], vec![2.0, 2.5]];
        let b = vec![vec![0.0, 0.0], vec![0.0, f64::NAN]];
        match paired_t_field(&a, &b) {
            Err(SpmError::NonFinite {
                set, curve, node, ..
            }) => assert_eq!((set, curve, node), ("b", 1, 1)),
            other => panic!("expected a NonFinite error, found {other:?}"),
        }
    }
}
