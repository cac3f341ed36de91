//! Fields with known properties for the tests: a seeded generator, Gaussian-smoothed noise, and residuals that
//! rotate in a plane so that their spread is constant and their smoothness is exactly computable.

use std::f64::consts::{LN_2, PI};

/// A 64-bit linear congruential generator (Knuth's MMIX constants): reproducible, and enough for test noise.
pub(crate) struct Lcg(u64);

impl Lcg {
    pub(crate) fn new(seed: u64) -> Self {
        Lcg(seed)
    }

    /// Uniform in (0, 1), from the top 53 bits.
    pub(crate) fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal by Box–Muller.
    pub(crate) fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
    }
}

/// `nodes` samples of white noise convolved with a Gaussian kernel of the given FWHM (in nodes), computed on a
/// padded stretch so that the kernel never runs off the end.
pub(crate) fn smoothed_noise(rng: &mut Lcg, nodes: usize, fwhm: f64) -> Vec<f64> {
    let sigma = fwhm / (8.0 * LN_2).sqrt();
    let half = (4.0 * sigma).ceil() as usize;
    let kernel: Vec<f64> = (0..=2 * half)
        .map(|j| {
            let x = j as f64 - half as f64;
            (-0.5 * (x / sigma).powi(2)).exp()
        })
        .collect();
    let noise: Vec<f64> = (0..nodes + 2 * half).map(|_| rng.normal()).collect();
    (0..nodes)
        .map(|q| kernel.iter().zip(&noise[q..]).map(|(k, z)| k * z).sum())
        .collect()
}

/// Four residual curves δ(cos ωq · u + sin ωq · v), with u = (1, −1, 0, 0)/√2 and v = (0, 0, 1, −1)/√2 both
/// orthogonal to (1, 1, 1, 1): at every node they sum to zero and their squares sum to δ².
pub(crate) fn rotating_residuals(nodes: usize, omega: f64, delta: f64) -> Vec<Vec<f64>> {
    let h = delta / 2f64.sqrt();
    let row =
        |f: &dyn Fn(f64) -> f64| -> Vec<f64> { (0..nodes).map(|q| f(omega * q as f64)).collect() };
    vec![
        row(&|x| h * x.cos()),
        row(&|x| -h * x.cos()),
        row(&|x| h * x.sin()),
        row(&|x| -h * x.sin()),
    ]
}

/// Pairs (a, b) whose differences are shift(q) plus the rotating residuals: with n = 4 and s = δ/√3 at every
/// node, t(q) = shift(q) · √4 / s = 2√3 · shift(q) / δ. The b curves are an arbitrary common shape, so that the
/// test sees a − b and not a alone.
pub(crate) fn rotating_pairs(
    nodes: usize,
    omega: f64,
    delta: f64,
    shift: impl Fn(usize) -> f64,
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let residuals = rotating_residuals(nodes, omega, delta);
    let b: Vec<Vec<f64>> = (0..residuals.len())
        .map(|i| {
            (0..nodes)
                .map(|q| 10.0 + (0.05 * q as f64 + i as f64).sin())
                .collect()
        })
        .collect();
    let a = b
        .iter()
        .zip(&residuals)
        .map(|(base, r)| (0..nodes).map(|q| base[q] + shift(q) + r[q]).collect())
        .collect();
    (a, b)
}
