//! Every result is checked against std's (glibc's) function, which is independent of these kernels.

use crate::kernel;

/// A fixed sequence, so a failure reproduces.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform on [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }

    /// ± m · 2^e with e uniform on [lo, hi): every magnitude gets its share.
    fn spread(&mut self, lo: i32, hi: i32) -> f64 {
        let e = lo + (self.next() % (hi - lo) as u64) as i32;
        let m = self.uniform(1.0, 2.0) * 2f64.powi(e);
        if self.next() & 1 == 1 { -m } else { m }
    }
}

/// How many doubles lie between `a` and `b`, counting across zero; infinite if either is NaN.
fn ulps(a: f64, b: f64) -> u64 {
    if a.is_nan() || b.is_nan() {
        return u64::MAX;
    }
    let order = |v: f64| {
        let bits = v.to_bits() as i64;
        if bits < 0 { i64::MIN - bits } else { bits }
    };
    order(a).abs_diff(order(b))
}

/// Two units: one for the kernel's own rounding (the fits' errors are a few hundredths of a unit, see
/// `coefficients.rs`) and one for std's, which is not correctly rounded either.
const MOST_ULPS: u64 = 2;

fn sin_cos_arguments() -> Vec<f64> {
    let mut rng = SplitMix(1);
    let mut x: Vec<f64> = (0..400_000).map(|_| rng.uniform(-8.0, 8.0)).collect();
    x.extend((0..100_000).map(|_| rng.uniform(-kernel::SIN_COS_LIMIT, kernel::SIN_COS_LIMIT)));
    x.extend((0..100_000).map(|_| rng.spread(-1074, 16)));
    // Next to the multiples of π/4, where the reduction cancels and the quadrant changes.
    for k in -4000..=4000 {
        let m = f64::from(k) * std::f64::consts::FRAC_PI_4;
        let mut v = m;
        for _ in 0..6 {
            x.extend([v, -v]);
            v = v.next_up();
        }
        v = m;
        for _ in 0..6 {
            v = v.next_down();
            x.push(v);
        }
    }
    x
}

#[test]
fn sines_and_cosines_are_within_two_ulps_of_std() {
    let x = sin_cos_arguments();
    let (sin, cos) = crate::sin_cos(&x);
    let (mut worst_sin, mut worst_cos) = ((0, 0.0), (0, 0.0));
    for (i, &v) in x.iter().enumerate() {
        let (s, c) = v.sin_cos();
        let (ds, dc) = (ulps(sin[i], s), ulps(cos[i], c));
        if ds > worst_sin.0 {
            worst_sin = (ds, v);
        }
        if dc > worst_cos.0 {
            worst_cos = (dc, v);
        }
    }
    assert!(
        worst_sin.0 <= MOST_ULPS && worst_cos.0 <= MOST_ULPS,
        "sin {} ulps at {:e}, cos {} ulps at {:e}",
        worst_sin.0,
        worst_sin.1,
        worst_cos.0,
        worst_cos.1
    );
}

#[test]
fn sine_and_cosine_special_values_are_std_s() {
    let specials = [
        0.0,
        -0.0,
        f64::MIN_POSITIVE,
        -5e-324,
        1e-300,
        65_536.0,
        65_536.5,
        -1e6,
        1e300,
        f64::MAX,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ];
    let (sin, cos) = crate::sin_cos(&specials);
    for (i, &v) in specials.iter().enumerate() {
        let (s, c) = v.sin_cos();
        if v.is_finite() {
            assert!(
                ulps(sin[i], s) <= MOST_ULPS,
                "sin {v:e}: {} against {s}",
                sin[i]
            );
            assert!(
                ulps(cos[i], c) <= MOST_ULPS,
                "cos {v:e}: {} against {c}",
                cos[i]
            );
        } else {
            assert!(sin[i].is_nan() && cos[i].is_nan(), "sin, cos of {v}");
        }
    }
    // The sign of a zero survives, as in std.
    assert!(sin[1] == 0.0 && sin[1].is_sign_negative());
    assert_eq!(cos[1], 1.0);
}

fn atan2_arguments() -> Vec<(f64, f64)> {
    let mut rng = SplitMix(2);
    let mut p: Vec<(f64, f64)> = (0..300_000)
        .map(|_| (rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)))
        .collect();
    p.extend((0..200_000).map(|_| (rng.spread(-60, 60), rng.spread(-60, 60))));
    p.extend((0..100_000).map(|_| (rng.spread(-1074, 1000), rng.spread(-1074, 1000))));
    // Ratios next to tan(π/8) and 1, where the reduction switches, in every octant.
    for _ in 0..50_000 {
        let x = rng.spread(-10, 10);
        let near = if rng.next() & 1 == 1 {
            kernel_tan_eighth()
        } else {
            1.0
        };
        let t = near * (1.0 + rng.uniform(-1e-6, 1e-6));
        let y = (x * t).copysign(rng.uniform(-1.0, 1.0));
        p.extend([(y, x), (x, y)]);
    }
    p
}

fn kernel_tan_eighth() -> f64 {
    (std::f64::consts::PI / 8.0).tan()
}

#[test]
fn arc_tangents_are_within_two_ulps_of_std() {
    let p = atan2_arguments();
    let (y, x): (Vec<f64>, Vec<f64>) = p.iter().copied().unzip();
    let out = crate::atan2(&y, &x);
    let mut worst = (0, 0.0, 0.0);
    for i in 0..p.len() {
        let d = ulps(out[i], y[i].atan2(x[i]));
        if d > worst.0 {
            worst = (d, y[i], x[i]);
        }
    }
    assert!(
        worst.0 <= MOST_ULPS,
        "{} ulps at atan2({:e}, {:e})",
        worst.0,
        worst.1,
        worst.2
    );
}

#[test]
fn arc_tangent_special_values_are_std_s() {
    let values = [
        0.0,
        -0.0,
        5e-324,
        -1.0,
        1.0,
        1e305,
        -f64::MAX,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ];
    let mut y = Vec::new();
    let mut x = Vec::new();
    for &a in &values {
        for &b in &values {
            y.push(a);
            x.push(b);
        }
    }
    let out = crate::atan2(&y, &x);
    for i in 0..y.len() {
        let want = y[i].atan2(x[i]);
        if want.is_nan() {
            assert!(out[i].is_nan(), "atan2({}, {}) = {}", y[i], x[i], out[i]);
        } else {
            // Zeros keep their sign and the axes give ±π/2, ±π exactly as std's.
            assert!(
                ulps(out[i], want) <= MOST_ULPS
                    && out[i].is_sign_negative() == want.is_sign_negative(),
                "atan2({}, {}) = {} against {want}",
                y[i],
                x[i],
                out[i]
            );
        }
    }
}

#[test]
fn every_path_gives_the_scalar_kernel_s_bits() {
    let mut rng = SplitMix(3);
    // A length that leaves a tail after every vector width.
    let x: Vec<f64> = (0..1_003).map(|_| rng.uniform(-20.0, 20.0)).collect();
    let y: Vec<f64> = (0..1_003).map(|_| rng.uniform(-20.0, 20.0)).collect();
    let (sin, cos) = crate::sin_cos(&x);
    let angles = crate::atan2(&y, &x);
    for i in 0..x.len() {
        let (s, c) = kernel::sin_cos(x[i]);
        assert_eq!(sin[i].to_bits(), s.to_bits(), "sin {}", x[i]);
        assert_eq!(cos[i].to_bits(), c.to_bits(), "cos {}", x[i]);
        assert_eq!(
            angles[i].to_bits(),
            kernel::atan2(y[i], x[i]).to_bits(),
            "atan2({}, {})",
            y[i],
            x[i]
        );
    }
    let mut one = [0.0];
    crate::atan2_into(&[1.0], &[1.0], &mut one);
    assert_eq!(one[0], std::f64::consts::FRAC_PI_4);
}
