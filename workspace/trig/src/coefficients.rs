//! Written by `coefficients.py`; do not edit by hand. Each polynomial's coefficients run from the highest
//! power down, for Horner's rule, and its fit's largest error on the interval is given beside it.
//! The leading part of each split constant is the rounded double that `std::f64::consts` also holds.

#![allow(clippy::approx_constant)]

/// sin r = r + r z SIN(z) for z = r^2, |r| <= pi/4; the fit's largest error is 1.16e-20.
pub const SIN: [f64; 7] = [
    -7.586697117706918e-13,
    1.6058531618986147e-10,
    -2.5052106232447578e-08,
    2.7557319219339167e-06,
    -0.00019841269841265065,
    0.008333333333333331,
    -0.16666666666666666,
];

/// cos r = 1 - z/2 + z^2 COS(z) for z = r^2, |r| <= pi/4; the fit's largest error is 1.28e-18.
pub const COS: [f64; 6] = [
    -1.1382632425521717e-11,
    2.08761462684032e-09,
    -2.7557317271729793e-07,
    2.480158729876569e-05,
    -0.0013888888888887398,
    0.041666666666666664,
];

/// atan u = u + u s ATAN(s) for s = u^2, |u| <= tan(pi/8); the fit's largest error is 3.16e-17.
pub const ATAN: [f64; 11] = [
    -0.01917688711906226,
    0.03923165829558719,
    -0.0508544973794026,
    0.0585814891280221,
    -0.06664511447381948,
    0.07692183190826087,
    -0.09090904578123903,
    0.11111111015256361,
    -0.14285714284666542,
    0.1999999999999552,
    -0.3333333333333333,
];

/// pi/2 as three doubles whose sum carries about 160 bits, for the reduction x - k pi/2.
pub const HALF_PI: [f64; 3] = [
    1.5707963267948966,
    6.123233995736766e-17,
    -1.4973849048591698e-33,
];
/// 2/pi rounded to a double: it only chooses k, so its rounding moves no result.
pub const TWO_OVER_PI: f64 = 0.6366197723675814;
/// pi/4 as a rounded double and the rest of it.
pub const QUARTER_PI: [f64; 2] = [0.7853981633974483, 3.061616997868383e-17];
/// tan(pi/8): above it, atan t is taken as pi/4 + atan((t - 1)/(t + 1)).
pub const TAN_EIGHTH_PI: f64 = 0.41421356237309503;
