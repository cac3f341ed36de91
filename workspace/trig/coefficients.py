#!/usr/bin/env python3
"""Writes src/coefficients.rs: the polynomial coefficients and split constants of armbench-trig.

Needs mpmath (`pip install mpmath`). Each polynomial is a Chebyshev least-squares fit (mpmath.chebyfit) of the
part of the function left after its leading terms, so that the last addition in the kernel is the large one and
the fit's error is scaled down by the small factor in front of it. Run: python3 coefficients.py > src/coefficients.rs
"""
import mpmath as mp

mp.mp.dps = 60

def sin_tail(z):
    # sin r = r + r z S(z), z = r^2
    if z == 0:
        return mp.mpf(-1) / 6
    r = mp.sqrt(z)
    return (mp.sin(r) / r - 1) / z

def cos_tail(z):
    # cos r = 1 - z/2 + z^2 C(z)
    if z == 0:
        return mp.mpf(1) / 24
    r = mp.sqrt(z)
    return (mp.cos(r) - 1 + z / 2) / (z * z)

def atan_tail(s):
    # atan u = u + u s A(s), s = u^2
    if s == 0:
        return mp.mpf(-1) / 3
    u = mp.sqrt(s)
    return (mp.atan(u) / u - 1) / s

QUARTER = (mp.pi / 4) ** 2
EIGHTH = mp.tan(mp.pi / 8) ** 2
fits = [
    ("SIN", sin_tail, QUARTER, 7, "sin r = r + r z SIN(z) for z = r^2, |r| <= pi/4"),
    ("COS", cos_tail, QUARTER, 6, "cos r = 1 - z/2 + z^2 COS(z) for z = r^2, |r| <= pi/4"),
    ("ATAN", atan_tail, EIGHTH, 11, "atan u = u + u s ATAN(s) for s = u^2, |u| <= tan(pi/8)"),
]

def split(x, parts):
    out = []
    for _ in range(parts):
        out.append(float(x))
        x -= mp.mpf(out[-1])
    return out

print("//! Written by `coefficients.py`; do not edit by hand. Each polynomial's coefficients run from the highest")
print("//! power down, for Horner's rule, and its fit's largest error on the interval is given beside it.")
print("//! The leading part of each split constant is the rounded double that `std::f64::consts` also holds.")
print()
print("#![allow(clippy::approx_constant)]")
print()
for name, f, hi, n, what in fits:
    poly, err = mp.chebyfit(f, [0, hi], n, error=True)
    print(f"/// {what}; the fit's largest error is {mp.nstr(err, 3)}.")
    print(f"pub const {name}: [f64; {n}] = [")
    for c in poly:
        print(f"    {float(c)!r},")
    print("];")
    print()
p1, p2, p3 = split(mp.pi / 2, 3)
print("/// pi/2 as three doubles whose sum carries about 160 bits, for the reduction x - k pi/2.")
print(f"pub const HALF_PI: [f64; 3] = [{p1!r}, {p2!r}, {p3!r}];")
print("/// 2/pi rounded to a double: it only chooses k, so its rounding moves no result.")
print(f"pub const TWO_OVER_PI: f64 = {float(2 / mp.pi)!r};")
for name, what, value in [("QUARTER_PI", "pi/4", mp.pi / 4)]:
    hi, lo = split(value, 2)
    print(f"/// {what} as a rounded double and the rest of it.")
    print(f"pub const {name}: [f64; 2] = [{hi!r}, {lo!r}];")
print("/// tan(pi/8): above it, atan t is taken as pi/4 + atan((t - 1)/(t + 1)).")
print(f"pub const TAN_EIGHTH_PI: f64 = {float(mp.tan(mp.pi / 8))!r};")
