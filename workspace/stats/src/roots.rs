//! Root finding for the decreasing functions of this crate: the t survival function and the expected Euler
//! characteristic, both solved for the height at which they reach a target.

/// The x in [lo, hi] where a decreasing f crosses zero, given f(lo) ≥ 0 ≥ f(hi) and `f` returning (f, f′).
///
/// Newton's step converges fast near the root but can overshoot far into a tail where f is flat; any step that
/// leaves the bracket is replaced by bisection, and the bracket shrinks every iteration, so it always ends.
pub(crate) fn solve_decreasing(f: impl Fn(f64) -> (f64, f64), mut lo: f64, mut hi: f64) -> f64 {
    const MAX_ITERATIONS: usize = 500;
    let mut x = 0.5 * (lo + hi);
    for _ in 0..MAX_ITERATIONS {
        let (value, slope) = f(x);
        if value == 0.0 {
            return x;
        }
        if value > 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - value / slope;
        let next = if newton.is_finite() && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        let scale = next.abs().max(f64::MIN_POSITIVE);
        if (next - x).abs() <= 4.0 * f64::EPSILON * scale || hi - lo <= 4.0 * f64::EPSILON * scale {
            return next;
        }
        x = next;
    }
    x
}

/// The first of hi, 2·hi, 4·hi, … at which a decreasing f is no longer positive, or None if f stays positive
/// up to 1e300.
pub(crate) fn upper_bracket(f: impl Fn(f64) -> f64, mut hi: f64) -> Option<f64> {
    while f(hi) > 0.0 {
        if hi > 1e300 {
            return None;
        }
        hi *= 2.0;
    }
    Some(hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_root_of_a_line_and_of_a_flat_tailed_curve() {
        let root = solve_decreasing(|x| (3.0 - x, -1.0), 0.0, 10.0);
        assert!((root - 3.0).abs() < 1e-14);
        // e^(−x) − e^(−20): Newton from the midpoint of [0, 40] jumps out of the bracket, bisection recovers.
        let target = (-20.0f64).exp();
        let root = solve_decreasing(|x| ((-x).exp() - target, -(-x).exp()), 0.0, 40.0);
        assert!((root - 20.0).abs() < 1e-12, "{root}");
    }

    #[test]
    fn bracket_doubles_until_the_sign_changes() {
        assert_eq!(upper_bracket(|x| 5.0 - x, 1.0), Some(8.0));
        assert_eq!(upper_bracket(|_| 1.0, 1.0), None);
    }
}
