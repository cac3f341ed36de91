//! Zero-lag Butterworth low-pass: the filter runs forward and backward, so the overall order is twice the
//! per-pass order, and each pass is designed at fc / C with C = (√2 − 1)^(1/(2n)) (0.802 for n = 2), so that the
//! combined response is −3 dB at the requested cutoff (Winter, Biomechanics and Motor Control, 4th ed., 2.2.4).
//! The ends are padded by odd reflection and the state starts at steady state, which keeps the end transients
//! small.

use std::f64::consts::PI;

#[derive(Clone, Copy, Debug)]
struct Section {
    b: [f64; 3],
    a: [f64; 2],
}

impl Section {
    fn run(&self, x: &mut [f64]) {
        let Some(&x0) = x.first() else { return };
        // Transposed direct form II, starting as if the input had always been x0.
        let mut z1 = (1.0 - self.b[0]) * x0;
        let mut z2 = (self.b[2] - self.a[1]) * x0;
        for v in x.iter_mut() {
            let input = *v;
            let y = self.b[0] * input + z1;
            z1 = self.b[1] * input - self.a[0] * y + z2;
            z2 = self.b[2] * input - self.a[1] * y;
            *v = y;
        }
    }
}

/// Per-pass Butterworth low-pass as biquad sections (and a first-order one for odd orders).
fn design(per_pass_order: u32, cutoff_hz: f64, rate_hz: f64) -> Vec<Section> {
    let k = (PI * cutoff_hz / rate_hz).tan();
    let n = per_pass_order;
    let mut sections = Vec::new();
    for i in 0..n / 2 {
        let q = 1.0 / (2.0 * ((2 * i + 1) as f64 * PI / (2 * n) as f64).sin());
        let norm = 1.0 / (1.0 + k / q + k * k);
        let b0 = k * k * norm;
        sections.push(Section {
            b: [b0, 2.0 * b0, b0],
            a: [2.0 * (k * k - 1.0) * norm, (1.0 - k / q + k * k) * norm],
        });
    }
    if n % 2 == 1 {
        let norm = 1.0 / (1.0 + k);
        sections.push(Section {
            b: [k * norm, k * norm, 0.0],
            a: [(k - 1.0) * norm, 0.0],
        });
    }
    sections
}

/// The per-pass design frequency that gives −3 dB at `cutoff_hz` after both passes.
pub fn corrected_cutoff(cutoff_hz: f64, overall_order: u32) -> f64 {
    let per_pass = f64::from((overall_order / 2).max(1));
    cutoff_hz / (2f64.sqrt() - 1.0).powf(1.0 / (2.0 * per_pass))
}

/// A zero-lag low-pass of `overall_order` (2, 4, 6, 8).
#[derive(Clone, Debug)]
pub struct LowPass {
    sections: Vec<Section>,
    pad: usize,
}

impl LowPass {
    pub fn new(overall_order: u32, cutoff_hz: f64, rate_hz: f64) -> Self {
        let design_hz = corrected_cutoff(cutoff_hz, overall_order);
        // Pad by about three periods of the cutoff: the transients have died out by then.
        let pad = (3.0 * rate_hz / cutoff_hz).ceil() as usize;
        LowPass {
            sections: design((overall_order / 2).max(1), design_hz, rate_hz),
            pad,
        }
    }

    /// Filters each run of finite samples on its own; NaN stays NaN.
    pub fn apply(&self, values: &mut [f64]) {
        let mut i = 0;
        while i < values.len() {
            if !values[i].is_finite() {
                i += 1;
                continue;
            }
            let start = i;
            while i < values.len() && values[i].is_finite() {
                i += 1;
            }
            self.apply_run(&mut values[start..i]);
        }
    }

    fn apply_run(&self, x: &mut [f64]) {
        let n = x.len();
        if n < 4 {
            return;
        }
        let pad = self.pad.min(n - 1);
        let mut buf = Vec::with_capacity(n + 2 * pad);
        // Odd reflection about each end keeps the value and the slope continuous.
        buf.extend((1..=pad).rev().map(|k| 2.0 * x[0] - x[k]));
        buf.extend_from_slice(x);
        buf.extend((1..=pad).map(|k| 2.0 * x[n - 1] - x[n - 1 - k]));
        for s in &self.sections {
            s.run(&mut buf);
        }
        buf.reverse();
        for s in &self.sections {
            s.run(&mut buf);
        }
        buf.reverse();
        x.copy_from_slice(&buf[pad..pad + n]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn amplitude_after(freq: f64, cutoff: f64, order: u32) -> f64 {
        let rate = 100.0;
        let mut x: Vec<f64> = (0..4000)
            .map(|i| (2.0 * PI * freq * i as f64 / rate).sin())
            .collect();
        LowPass::new(order, cutoff, rate).apply(&mut x);
        let middle = &x[1000..3000];
        middle.iter().map(|v| v.abs()).fold(0.0, f64::max)
    }

    #[test]
    fn gain_is_minus_3_db_at_the_requested_cutoff_after_both_passes() {
        for order in [2, 4, 6, 8] {
            let gain = amplitude_after(6.0, 6.0, order);
            assert!((gain - 0.5f64.sqrt()).abs() < 0.01, "order {order}: {gain}");
        }
    }

    #[test]
    fn passes_slow_motion_and_removes_fast_noise() {
        assert!((amplitude_after(0.5, 6.0, 4) - 1.0).abs() < 1e-3);
        assert!(amplitude_after(25.0, 6.0, 4) < 0.01);
    }

    #[test]
    fn zero_lag_and_flat_ends() {
        let rate = 100.0;
        let f = |i: usize| (2.0 * PI * 0.5 * i as f64 / rate).sin() + 0.3 * i as f64 / rate;
        let mut x: Vec<f64> = (0..500).map(f).collect();
        LowPass::new(4, 6.0, rate).apply(&mut x);
        for (i, v) in x.iter().enumerate() {
            assert!((v - f(i)).abs() < 2e-3, "{i}: {v} vs {}", f(i));
        }
    }

    #[test]
    fn the_correction_factor_is_0_802_for_the_usual_4th_order() {
        assert!((6.0 / corrected_cutoff(6.0, 4) - 0.802).abs() < 5e-4);
    }
}
