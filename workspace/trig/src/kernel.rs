//! One element at a time, without branches, so that a loop over a column compiles to vector code. Every step is
//! an IEEE operation or a fused multiply-add, so the vector and scalar loops give the same bits on every machine.

use crate::coefficients::{ATAN, COS, HALF_PI, QUARTER_PI, SIN, TAN_EIGHTH_PI, TWO_OVER_PI};

/// 1.5 · 2⁵²: adding it rounds to an integer, and leaves that integer in the low bits of the mantissa.
const SHIFT: f64 = 6_755_399_441_055_744.0;

/// Beyond this the kernel's reduction by π/2 would lose accuracy; such angles, and non-finite ones, go to std.
pub const SIN_COS_LIMIT: f64 = 65_536.0;

/// Arguments whose larger magnitude is beyond this could overflow `num + den`; they go to std.
const ATAN2_LIMIT: f64 = 1e300;

#[inline(always)]
fn horner<const N: usize>(z: f64, c: &[f64; N]) -> f64 {
    let mut p = c[0];
    for &k in &c[1..] {
        p = p.mul_add(z, k);
    }
    p
}

/// Whether [`sin_cos`] is accurate for `x`.
#[inline(always)]
pub fn sin_cos_fits(x: f64) -> bool {
    x.abs() <= SIN_COS_LIMIT
}

/// (sin x, cos x) for `sin_cos_fits(x)`.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let shifted = x.mul_add(TWO_OVER_PI, SHIFT);
    let k = shifted - SHIFT;
    // x = k π/2 + r, |r| ≤ π/4: the first step is exact near each multiple (Sterbenz), the next two add back
    // the bits of π/2 a double cannot hold.
    let r = (-k).mul_add(HALF_PI[0], x);
    let r = (-k).mul_add(HALF_PI[1], r);
    let r = (-k).mul_add(HALF_PI[2], r);
    // Without a reduction r is x itself, and so keeps the sign of a zero that the last step (P3 < 0) drops.
    let r = if k == 0.0 { x } else { r };
    let z = r * r;
    // sin r has the sign of r, and the copy keeps it for r = −0, where the sum would give +0.
    let s = (r * z).mul_add(horner(z, &SIN), r).copysign(r);
    let c = z.mul_add(z.mul_add(horner(z, &COS), -0.5), 1.0);
    // k mod 4, two's complement in the low bits, picks the quadrant: swap on odd k, and flip the signs that
    // sin(r + kπ/2) and cos(r + kπ/2) take there.
    let quadrant = shifted.to_bits() & 3;
    let odd = quadrant & 1 == 1;
    let (sin, cos) = if odd { (c, s) } else { (s, c) };
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = ((quadrant + 1) & 2) << 62;
    (
        f64::from_bits(sin.to_bits() ^ sin_sign),
        f64::from_bits(cos.to_bits() ^ cos_sign),
    )
}

/// Whether [`atan2`] is accurate for (y, x): both finite, not both zero, and not near overflow.
#[inline(always)]
pub fn atan2_fits(y: f64, x: f64) -> bool {
    let larger = x.abs().max(y.abs());
    x.is_finite() && y.is_finite() && larger > 0.0 && larger < ATAN2_LIMIT
}

/// atan2(y, x) for `atan2_fits(y, x)`.
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let (num, den) = if swap { (ax, ay) } else { (ay, ax) };
    // atan(num/den) on [0, π/4]: directly up to tan(π/8), and above it as π/4 + atan(u), u = (t − 1)/(t + 1),
    // which is taken from num and den themselves so that the rounding of t does not enter it.
    let t = num / den;
    let big = t > TAN_EIGHTH_PI;
    let u = if big { (num - den) / (num + den) } else { t };
    let s = u * u;
    let a = (u * s).mul_add(horner(s, &ATAN), u);
    // The octant turns a into m π/4 ± a with m in 0..=4 (π/4 − … when the arguments were swapped, π − … for
    // x < 0). m π/4 is taken as its rounded product and that product's exact error, so that only the small
    // sums round before the last addition.
    let negative = x < 0.0;
    let b = if big { 1.0 } else { 0.0 };
    let m = match (swap, negative) {
        (false, false) => b,
        (true, false) => 2.0 - b,
        (true, true) => 2.0 + b,
        (false, true) => 4.0 - b,
    };
    let a = if swap != negative { -a } else { a };
    let hi = m * QUARTER_PI[0];
    let lo = m.mul_add(QUARTER_PI[0], -hi) + m * QUARTER_PI[1];
    let r = hi + (lo + a);
    r.copysign(y)
}
