//! Student's t distribution: density, CDF, survival function and its inverse.

use std::f64::consts::PI;

use crate::error::SpmError;
use crate::roots::{solve_decreasing, upper_bracket};
use crate::special::{beta_regularized, ln_gamma};

/// Student's t distribution with `df` degrees of freedom (any positive real, not only integers).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StudentT {
    df: f64,
    /// ln of the density's constant Γ((ν+1)/2) / (Γ(ν/2) √(νπ)), computed once.
    ln_norm: f64,
}

impl StudentT {
    pub fn new(df: f64) -> Result<Self, SpmError> {
        if !(df.is_finite() && df > 0.0) {
            return Err(SpmError::InvalidDegreesOfFreedom {
                above: 0.0,
                found: df,
            });
        }
        let ln_norm = ln_gamma(0.5 * (df + 1.0)) - ln_gamma(0.5 * df) - 0.5 * (df * PI).ln();
        Ok(StudentT { df, ln_norm })
    }

    pub fn df(&self) -> f64 {
        self.df
    }

    pub fn pdf(&self, t: f64) -> f64 {
        (self.ln_norm - 0.5 * (self.df + 1.0) * (t * t / self.df).ln_1p()).exp()
    }

    /// P(T ≤ t).
    pub fn cdf(&self, t: f64) -> f64 {
        self.sf(-t)
    }

    /// P(T > t) = ½ I_x(ν/2, ½) with x = ν/(ν + t²) for t ≥ 0, and 1 − P(T > −t) below 0.
    ///
    /// Both x and 1 − x = t²/(ν + t²) are formed directly, so the far tail keeps its relative precision.
    pub fn sf(&self, t: f64) -> f64 {
        if t.is_nan() {
            return f64::NAN;
        }
        let upper_tail = |t: f64| {
            if t == f64::INFINITY {
                return 0.0;
            }
            let denominator = self.df + t * t;
            0.5 * beta_regularized(
                0.5 * self.df,
                0.5,
                self.df / denominator,
                t * t / denominator,
            )
        };
        if t >= 0.0 {
            upper_tail(t)
        } else {
            1.0 - upper_tail(-t)
        }
    }

    /// The t with P(T > t) = p, for p in (0, 1): the critical value of a one-tailed test at level p.
    pub fn isf(&self, p: f64) -> Result<f64, SpmError> {
        if !(p > 0.0 && p < 1.0) {
            return Err(SpmError::InvalidProbability { found: p });
        }
        if p > 0.5 {
            // Solve in the upper tail, where P(T > t) is small and keeps its digits, and mirror.
            return Ok(-self.isf(1.0 - p)?);
        }
        if p == 0.5 {
            return Ok(0.0);
        }
        let excess = |t: f64| self.sf(t) - p;
        let hi = upper_bracket(excess, 1.0).ok_or(SpmError::InvalidProbability { found: p })?;
        Ok(solve_decreasing(|t| (excess(t), -self.pdf(t)), 0.0, hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(df: f64) -> Result<StudentT, SpmError> {
        StudentT::new(df)
    }

    #[test]
    fn quantiles_match_the_printed_table() -> Result<(), SpmError> {
        // Two-tailed 5 % critical values t_{0.975, ν}, as printed to four decimals in standard t tables.
        let table = [
            (1.0, 12.7062),
            (2.0, 4.3027),
            (5.0, 2.5706),
            (10.0, 2.2281),
            (20.0, 2.0860),
            (30.0, 2.0423),
            (120.0, 1.9799),
        ];
        for (df, expected) in table {
            let got = t(df)?.isf(0.025)?;
            assert!(
                (got - expected).abs() < 1e-4,
                "t_0.975,{df}: expected {expected}, got {got}"
            );
        }
        // One-tailed 0.5 % and 5 % columns.
        let got = t(10.0)?.isf(0.005)?;
        assert!((got - 3.1693).abs() < 1e-4, "{got}");
        let got = t(5.0)?.isf(0.05)?;
        assert!((got - 2.0150).abs() < 1e-4, "{got}");
        Ok(())
    }

    #[test]
    fn one_and_two_degrees_of_freedom_match_their_closed_forms() -> Result<(), SpmError> {
        // ν = 1 is Cauchy: P(T > x) = ½ − atan(x)/π. ν = 2: P(T > x) = ½ − x / (2 √(2 + x²)).
        let (cauchy, two) = (t(1.0)?, t(2.0)?);
        for &x in &[-30.0, -2.5, -0.3, 0.0, 0.7, 4.0, 1e3] {
            let expected = 0.5 - f64::atan(x) / PI;
            assert!((cauchy.sf(x) - expected).abs() < 1e-14, "ν=1, x={x}");
            let expected = 0.5 - x / (2.0 * (2.0 + x * x).sqrt());
            assert!((two.sf(x) - expected).abs() < 1e-14, "ν=2, x={x}");
        }
        // Quantiles: ν = 1 gives tan(π(½ − p)) = 1/tan(πp) (the second form keeps its digits for small p);
        // ν = 2 gives x = (1−2p) √(2 / (1 − (1−2p)²)) = (1−2p) / √(2p(1−p)).
        for &p in &[1e-8, 0.001, 0.025, 0.2, 0.5, 0.9] {
            let expected = 1.0 / (PI * p).tan();
            let got = cauchy.isf(p)?;
            assert!(
                (got - expected).abs() <= 1e-10 * (1.0 + expected.abs()),
                "ν=1 p={p}: {got} vs {expected}"
            );
            let expected = (1.0 - 2.0 * p) / (2.0 * p * (1.0 - p)).sqrt();
            let got = two.isf(p)?;
            assert!(
                (got - expected).abs() <= 1e-10 * (1.0 + expected.abs()),
                "ν=2 p={p}: {got} vs {expected}"
            );
        }
        Ok(())
    }

    #[test]
    fn far_tail_keeps_relative_precision() -> Result<(), SpmError> {
        // Cauchy: P(T > x) = atan(1/x)/π for x > 0, about 1/(πx) far out.
        let x: f64 = 1e8;
        let expected = (1.0 / x).atan() / PI;
        let got = t(1.0)?.sf(x);
        assert!(
            ((got - expected) / expected).abs() < 1e-10,
            "{got} vs {expected}"
        );
        Ok(())
    }

    #[test]
    fn many_degrees_of_freedom_approach_the_normal() -> Result<(), SpmError> {
        // z_0.975 = 1.959963985; the first correction is (z³ + z)/(4ν), 2.4e-6 at ν = 1e6.
        let got = t(1e6)?.isf(0.025)?;
        assert!((got - 1.959_966_4).abs() < 1e-6, "{got}");
        Ok(())
    }

    #[test]
    fn symmetric_and_complementary() -> Result<(), SpmError> {
        for &df in &[1.0, 3.5, 9.0, 60.0] {
            let dist = t(df)?;
            for &x in &[0.0, 0.4, 1.7, 3.2, 11.0] {
                assert!((dist.cdf(-x) - dist.sf(x)).abs() < 1e-15);
                assert!((dist.cdf(x) + dist.sf(x) - 1.0).abs() < 1e-15);
                assert!((dist.pdf(x) - dist.pdf(-x)).abs() < 1e-18);
            }
            assert_eq!(dist.sf(0.0), 0.5);
            for &p in &[0.01, 0.3] {
                assert!((dist.isf(p)? + dist.isf(1.0 - p)?).abs() < 1e-12);
            }
        }
        Ok(())
    }

    #[test]
    fn density_integrates_to_the_cdf() -> Result<(), SpmError> {
        // Simpson's rule on the density from 0 to 2 against P(0 < T ≤ 2) = ½ − P(T > 2).
        let dist = t(4.0)?;
        let steps = 2000;
        let h = 2.0 / steps as f64;
        let mut sum = dist.pdf(0.0) + dist.pdf(2.0);
        for i in 1..steps {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            sum += w * dist.pdf(i as f64 * h);
        }
        let integral = sum * h / 3.0;
        assert!((integral - (0.5 - dist.sf(2.0))).abs() < 1e-12);
        Ok(())
    }

    #[test]
    fn rejects_bad_parameters() {
        for df in [0.0, -2.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                StudentT::new(df),
                Err(SpmError::InvalidDegreesOfFreedom { .. })
            ));
        }
        let Ok(dist) = StudentT::new(3.0) else {
            panic!("3 degrees of freedom are valid");
        };
        for p in [0.0, 1.0, -0.1, f64::NAN] {
            assert!(matches!(
                dist.isf(p),
                Err(SpmError::InvalidProbability { .. })
            ));
        }
    }
}
