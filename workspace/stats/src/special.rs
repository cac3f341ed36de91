//! The special functions behind the t distribution: log-gamma and the regularized incomplete beta function.

use std::f64::consts::PI;

/// Lanczos coefficients for g = 7 and nine terms; they give lnΓ to about 15 significant digits for x ≥ ½.
const LANCZOS_G: f64 = 7.0;
const LANCZOS: [f64; 9] = [
    0.9999999999998099,
    676.5203681218851,
    -1259.1392167224028,
    771.3234287776531,
    -176.6150291621406,
    12.507343278686905,
    -0.13857109526572012,
    9.984369578019572e-6,
    1.5056327351493116e-7,
];

/// ln Γ(x) for x > 0 (NaN otherwise).
pub(crate) fn ln_gamma(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 {
        return f64::NAN;
    }
    if x < 0.5 {
        // The series loses accuracy below ½; Euler's reflection Γ(x)Γ(1−x) = π / sin(πx) brings x above it.
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let z = x - 1.0;
    let mut series = LANCZOS[0];
    for (k, c) in LANCZOS.iter().enumerate().skip(1) {
        series += c / (z + k as f64);
    }
    let t = z + LANCZOS_G + 0.5;
    0.5 * (2.0 * PI).ln() + (z + 0.5) * t.ln() - t + series.ln()
}

/// ln B(a, b) = ln Γ(a) + ln Γ(b) − ln Γ(a + b).
pub(crate) fn ln_beta(a: f64, b: f64) -> f64 {
    ln_gamma(a) + ln_gamma(b) - ln_gamma(a + b)
}

/// The regularized incomplete beta function I_x(a, b) for a, b > 0, given both x and y = 1 − x.
///
/// The caller passes y because the t distribution's tails need 1 − x where x is within rounding of 1, and
/// forming 1 − x there would lose every digit.
///
/// The continued fraction I_x(a,b) = xᵃ yᵇ / (a B(a,b)) · 1/(1 + d₁/(1 + d₂/(1 + …))), with
/// d₂ₘ₊₁ = −(a+m)(a+b+m)x / ((a+2m)(a+2m+1)) and d₂ₘ = m(b−m)x / ((a+2m−1)(a+2m)), converges quickly for
/// x < (a+1)/(a+b+2); above that point the symmetry I_x(a,b) = 1 − I_y(b,a) moves x below it.
pub(crate) fn beta_regularized(a: f64, b: f64, x: f64, y: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if y <= 0.0 {
        return 1.0;
    }
    if x < (a + 1.0) / (a + b + 2.0) {
        beta_series_front(a, b, x, y) / beta_continued_fraction(a, b, x)
    } else {
        1.0 - beta_series_front(b, a, y, x) / beta_continued_fraction(b, a, y)
    }
}

/// xᵃ yᵇ / (a B(a,b)), in logarithms because xᵃ alone underflows for large a.
fn beta_series_front(a: f64, b: f64, x: f64, y: f64) -> f64 {
    (a * ln_of(x, y) + b * ln_of(y, x) - ln_beta(a, b)).exp() / a
}

/// ln x, taken through ln(1 − y) when x is near 1 so that its small distance from 1 keeps its digits.
fn ln_of(x: f64, y: f64) -> f64 {
    if x > 0.5 { (-y).ln_1p() } else { x.ln() }
}

/// The denominator 1 + d₁/(1 + d₂/(1 + …)) by the modified Lentz method.
fn beta_continued_fraction(a: f64, b: f64, x: f64) -> f64 {
    // Lentz divides by partial numerators and denominators; a tiny stand-in for zero keeps it going.
    const TINY: f64 = 1e-300;
    const MAX_TERMS: usize = 100_000;
    let mut value = 1.0;
    let mut c = 1.0;
    let mut d = 0.0;
    for j in 1..=MAX_TERMS {
        let m = (j / 2) as f64;
        let term = if j % 2 == 1 {
            -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0))
        } else {
            m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m))
        };
        d = 1.0 + term * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + term / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let step = c * d;
        value *= step;
        if (step - 1.0).abs() <= f64::EPSILON {
            break;
        }
    }
    value
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_ln_gamma(x: f64, expected: f64) {
        let got = ln_gamma(x);
        assert!(
            (got - expected).abs() <= 1e-12 * (1.0 + expected.abs()),
            "ln Γ({x}): expected {expected}, got {got}"
        );
    }

    #[test]
    fn ln_gamma_matches_factorials_and_half_integers() {
        // Γ(n) = (n−1)!, Γ(½) = √π, Γ(3/2) = √π/2, Γ(1/3) from its tabulated value 2.678938534707747.
        check_ln_gamma(1.0, 0.0);
        check_ln_gamma(2.0, 0.0);
        check_ln_gamma(5.0, 24f64.ln());
        check_ln_gamma(11.0, 3_628_800f64.ln());
        check_ln_gamma(0.5, PI.sqrt().ln());
        check_ln_gamma(1.5, (PI.sqrt() / 2.0).ln());
        check_ln_gamma(1.0 / 3.0, 2.678_938_534_707_747_6f64.ln());
        // Stirling with its 1/(12x) and 1/(360x³) terms is exact to ~1e-17 at x = 1000.
        let x: f64 = 1000.0;
        let stirling = (x - 0.5) * x.ln() - x + 0.5 * (2.0 * PI).ln() + 1.0 / (12.0 * x)
            - 1.0 / (360.0 * x.powi(3));
        check_ln_gamma(x, stirling);
    }

    #[test]
    fn ln_gamma_rejects_non_positive() {
        assert!(ln_gamma(0.0).is_nan());
        assert!(ln_gamma(-1.5).is_nan());
    }

    #[test]
    fn incomplete_beta_matches_closed_forms() {
        // I_x(a, 1) = xᵃ, I_x(1, b) = 1 − (1−x)ᵇ, I_x(½, ½) = (2/π) asin √x.
        for &x in &[1e-6, 0.1, 0.37, 0.5, 0.8, 0.999_999] {
            let y = 1.0 - x;
            for &a in &[0.5, 2.0, 7.5] {
                let got = beta_regularized(a, 1.0, x, y);
                assert!((got - x.powf(a)).abs() < 1e-13, "I_{x}({a}, 1) = {got}");
                let got = beta_regularized(1.0, a, x, y);
                assert!(
                    (got - (1.0 - y.powf(a))).abs() < 1e-13,
                    "I_{x}(1, {a}) = {got}"
                );
            }
            let got = beta_regularized(0.5, 0.5, x, y);
            let expected = 2.0 / PI * x.sqrt().asin();
            assert!((got - expected).abs() < 1e-13, "I_{x}(½, ½) = {got}");
        }
    }

    #[test]
    fn incomplete_beta_ends() {
        assert_eq!(beta_regularized(2.0, 3.0, 0.0, 1.0), 0.0);
        assert_eq!(beta_regularized(2.0, 3.0, 1.0, 0.0), 1.0);
    }
}
