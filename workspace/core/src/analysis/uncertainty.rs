//! Anthropometric uncertainty by Monte Carlo. The segment masses, centre-of-mass ratios and radii of gyration
//! are regression estimates, so each draw scales them by (1 + cv·z), z standard normal truncated at ±3; the
//! lengths are measured and stay. Only the model step repeats: the kinematics do not depend on the parameters,
//! so each draw sends the used reps' samples, already filtered and differentiated, to the model plugin again.
//!
//! A subject's draws depend only on the seed, the subject's id and the draw's number, so every trial of a
//! subject sees the same arms: a dumbbell and an exoskeleton trial are compared draw by draw, and the spread of
//! their difference is the spread of a difference, not of two independent estimates.

use crate::fingerprint::Sha256;
use armbench_plugin_api::{SegmentParams, SubjectParams};
use serde::{Deserialize, Serialize};

use super::settings::Uncertainty;

/// One trial's draws, for its used reps: the mean curve of the driven-joint torque on the normalisation points
/// (draw after draw, `points` values each), and the two peaks the comparison reads, each the mean over the used
/// reps of the rep's peak as in the summary.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct TrialDraws {
    pub points: usize,
    pub torque: Vec<f64>,
    pub peak_torque: Vec<f64>,
    pub peak_inertial: Vec<f64>,
    /// Whether the draws came from the model's sensitivities (it was affine in the parameters, checked on the
    /// first draw) rather than a model call each.
    pub affine: bool,
}

impl TrialDraws {
    pub fn draws(&self) -> usize {
        self.peak_torque.len()
    }

    /// Draw `k`'s mean torque curve.
    pub fn curve(&self, k: usize) -> &[f64] {
        &self.torque[k * self.points..(k + 1) * self.points]
    }
}

/// SplitMix64 (Steele et al. 2014): small, seedable, and good enough to drive Box–Muller.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn uniform(&mut self) -> f64 {
        ((self.next() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal, truncated to ±3 by redrawing.
    fn truncated_normal(&mut self) -> f64 {
        loop {
            let (u, v) = (self.uniform(), self.uniform());
            let z = (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos();
            if z.abs() <= 3.0 {
                return z;
            }
        }
    }
}

fn stream(seed: u64, subject: &str, draw: usize) -> SplitMix {
    let digest = Sha256::new()
        .chain(&seed.to_le_bytes())
        .chain(subject.as_bytes())
        .chain(&(draw as u64).to_le_bytes())
        .finish();
    let mut bytes = [0u8; 8];
    bytes.copy_from_slice(&digest[..8]);
    SplitMix(u64::from_le_bytes(bytes))
}

/// The subject's parameters in draw `k`.
pub fn draw_subject(base: &SubjectParams, u: &Uncertainty, k: usize) -> SubjectParams {
    let mut rng = stream(u.seed, &base.id, k);
    let mut segment = |s: &SegmentParams| {
        let mass = s.mass_kg * (1.0 + u.cv.mass * rng.truncated_normal());
        let com = s.com_ratio * (1.0 + u.cv.com_ratio * rng.truncated_normal());
        let gyration = s.gyration_ratio * (1.0 + u.cv.gyration_ratio * rng.truncated_normal());
        SegmentParams {
            length_m: s.length_m,
            mass_kg: mass,
            // A CV of at most 0.3 keeps these positive; a centre of mass cannot leave its segment.
            com_ratio: com.min(1.0),
            gyration_ratio: gyration,
        }
    };
    let upper_arm = segment(&base.upper_arm);
    let forearm = segment(&base.forearm);
    SubjectParams {
        upper_arm,
        forearm,
        ..base.clone()
    }
}

/// What one draw of the model gives for the used reps: per rep, the driven-joint torque and its inertial part on
/// the rep's samples.
#[derive(Clone, Debug)]
pub struct RepTorques {
    pub torque: Vec<Vec<f64>>,
    pub inertial: Vec<Vec<f64>>,
}

fn signed_peak(x: &[f64]) -> f64 {
    x.iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(
            0.0,
            |best: f64, v| if v.abs() > best.abs() { v } else { best },
        )
}

/// The inertial parameters a rigid-body torque is affine in, per segment: mass, first moment about the
/// proximal joint (m c L) and moment of inertia about it (m (k² + c²) L²).
fn linear_parameters(p: &SubjectParams) -> [f64; 6] {
    let of = |s: &SegmentParams| {
        let l = s.length_m;
        [
            s.mass_kg,
            s.mass_kg * s.com_ratio * l,
            s.mass_kg * (s.gyration_ratio.powi(2) + s.com_ratio.powi(2)) * l * l,
        ]
    };
    let (a, f) = (of(&p.upper_arm), of(&p.forearm));
    [a[0], a[1], a[2], f[0], f[1], f[2]]
}

/// The parameters with these linear parameters, when they describe a real segment (positive mass and
/// radius of gyration, centre of mass within it).
fn from_linear(base: &SubjectParams, pi: &[f64; 6]) -> Option<SubjectParams> {
    let of = |s: &SegmentParams, m: f64, first: f64, second: f64| {
        let l = s.length_m;
        let c = first / (m * l);
        let k2 = second / (m * l * l) - c * c;
        (m > 0.0 && c > 0.0 && c <= 1.0 && k2 > 0.0).then(|| SegmentParams {
            length_m: l,
            mass_kg: m,
            com_ratio: c,
            gyration_ratio: k2.sqrt(),
        })
    };
    Some(SubjectParams {
        upper_arm: of(&base.upper_arm, pi[0], pi[1], pi[2])?,
        forearm: of(&base.forearm, pi[3], pi[4], pi[5])?,
        ..base.clone()
    })
}

/// The reps' torques as one vector, and back: what the linear combination works on.
fn flatten(r: &RepTorques) -> Vec<f64> {
    r.torque
        .iter()
        .chain(&r.inertial)
        .flatten()
        .copied()
        .collect()
}

fn unflatten(shape: &RepTorques, values: &[f64]) -> RepTorques {
    let mut at = 0;
    let mut take = |parts: &[Vec<f64>]| -> Vec<Vec<f64>> {
        parts
            .iter()
            .map(|p| {
                let part = values[at..at + p.len()].to_vec();
                at += p.len();
                part
            })
            .collect()
    };
    let torque = take(&shape.torque);
    let inertial = take(&shape.inertial);
    RepTorques { torque, inertial }
}

/// Runs the draws through `model` and keeps each draw's mean curve and peaks. `model` gets the drawn
/// parameters and returns the torques of every used rep.
///
/// Rigid-body joint torques are affine in each segment's mass, first moment and moment of inertia about its
/// proximal joint, whatever the device adds. So the model is asked seven times (the nominal arm and each
/// of those six moved by 10 %), and every draw is the nominal torque plus the six sensitivities times the
/// draw's change: a few hundred draws cost what eight trials' model steps cost, not a few hundred. The model
/// is a plugin, and a plugin may not be affine (one that refits a device to the arm, say), so the first draw
/// is also computed in full and compared: unless the two agree to 1e-9 of the torque's size, every draw is
/// computed in full instead.
pub fn propagate<E>(
    base: &SubjectParams,
    u: &Uncertainty,
    points: usize,
    mut model: impl FnMut(&SubjectParams) -> Result<RepTorques, E>,
) -> Result<TrialDraws, E> {
    let mut out = TrialDraws {
        points,
        torque: Vec::with_capacity(u.draws * points),
        peak_torque: Vec::with_capacity(u.draws),
        peak_inertial: Vec::with_capacity(u.draws),
        affine: false,
    };
    let nominal = model(base)?;
    let first_draw = draw_subject(base, u, 0);
    let first = model(&first_draw)?;
    let linear = sensitivities(base, &nominal, &mut model)?.filter(|(pi0, slopes)| {
        let predicted = predict(&nominal, pi0, slopes, &linear_parameters(&first_draw));
        let full = flatten(&first);
        let size = full.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        predicted.len() == full.len()
            && predicted
                .iter()
                .zip(&full)
                .all(|(p, f)| (p - f).abs() <= 1e-9 * size || (p.is_nan() && f.is_nan()))
    });
    out.affine = linear.is_some();
    keep(&mut out, &first, points);
    match &linear {
        Some((pi0, slopes)) => {
            let pis: Vec<[f64; 6]> = (1..u.draws)
                .map(|k| linear_parameters(&draw_subject(base, u, k)))
                .collect();
            Affine::new(&nominal, *pi0, slopes, points).keep(&mut out, &pis);
        }
        None => {
            for k in 1..u.draws {
                keep(&mut out, &model(&draw_subject(base, u, k))?, points);
            }
        }
    }
    Ok(out)
}

/// An affine model's draws without each draw's torques written out. Resampling and averaging are linear, so a
/// draw's mean curve is the nominal mean curve plus each sensitivity's mean curve times the draw's change; its
/// peaks are found in one pass over the reps' samples, each sample summed in the order [`predict`] sums it.
struct Affine {
    /// Per part (torque, inertial), per rep, per sample: the nominal value and its six slopes side by side, so
    /// that one sample's seven numbers are read once for every draw.
    rows: [Vec<Vec<[f64; 7]>>; 2],
    pi0: [f64; 6],
    mean: Vec<f64>,
    mean_slopes: Vec<Vec<f64>>,
}

impl Affine {
    fn new(nominal: &RepTorques, pi0: [f64; 6], slopes: &[Vec<f64>], points: usize) -> Self {
        let slopes: Vec<RepTorques> = slopes.iter().map(|s| unflatten(nominal, s)).collect();
        let rows = |part: fn(&RepTorques) -> &Vec<Vec<f64>>| -> Vec<Vec<[f64; 7]>> {
            part(nominal)
                .iter()
                .enumerate()
                .map(|(r, rep)| {
                    rep.iter()
                        .enumerate()
                        .map(|(i, &x)| {
                            let mut row = [x; 7];
                            for (cell, s) in row[1..].iter_mut().zip(&slopes) {
                                *cell = part(s)[r][i];
                            }
                            row
                        })
                        .collect()
                })
                .collect()
        };
        Affine {
            rows: [rows(|r| &r.torque), rows(|r| &r.inertial)],
            mean: mean_curve(&nominal.torque, points),
            mean_slopes: slopes
                .iter()
                .map(|s| mean_curve(&s.torque, points))
                .collect(),
            pi0,
        }
    }

    /// Keeps the draws with these linear parameters, in order. The draws run in the innermost loop: each draw's
    /// sum is a chain of six dependent additions, and interleaving the draws' chains keeps the adder busy where
    /// one draw at a time would wait on each addition in turn.
    fn keep(&self, out: &mut TrialDraws, pis: &[[f64; 6]]) {
        // The change of each parameter, parameter by parameter, so the draws of one parameter are contiguous.
        let d: Vec<Vec<f64>> = (0..6)
            .map(|j| pis.iter().map(|pi| pi[j] - self.pi0[j]).collect())
            .collect();
        for k in 0..pis.len() {
            let mut mean = self.mean.clone();
            for (slope, dj) in self.mean_slopes.iter().zip(&d) {
                for (m, s) in mean.iter_mut().zip(slope) {
                    *m += s * dj[k];
                }
            }
            out.torque.extend(mean);
        }
        let [torque, inertial] = &self.rows;
        out.peak_torque.extend(mean_peaks(torque, &d, pis.len()));
        out.peak_inertial
            .extend(mean_peaks(inertial, &d, pis.len()));
    }
}

/// Per draw, the mean over the reps of the rep's signed peak, each sample being the nominal value plus each
/// slope times the draw's change (`d[j][k]`: parameter `j`, draw `k`), added in parameter order.
fn mean_peaks(reps: &[Vec<[f64; 7]>], d: &[Vec<f64>], draws: usize) -> Vec<f64> {
    let n = reps.len().max(1) as f64;
    let d: [&[f64]; 6] = std::array::from_fn(|j| &d[j][..draws]);
    let widest: [f64; 6] =
        std::array::from_fn(|j| d[j].iter().fold(0.0, |m: f64, x| m.max(x.abs())));
    let mut sum = vec![0.0; draws];
    let mut best = vec![0.0_f64; draws];
    let mut rows = Vec::new();
    for rep in reps {
        best.fill(0.0);
        candidates(rep, &widest, &mut rows);
        for row in &rows {
            for (k, b) in best.iter_mut().enumerate() {
                let mut v = row[0];
                for j in 0..6 {
                    v += row[j + 1] * d[j][k];
                }
                if v.is_finite() && v.abs() > b.abs() {
                    *b = v;
                }
            }
        }
        for (s, b) in sum.iter_mut().zip(&best) {
            *s += b;
        }
    }
    sum.iter().map(|s| s / n).collect()
}

/// The samples of a rep that can be some draw's peak, in order. A draw moves sample `i` by at most
/// `r_i = Σ_j |s_ij| · max_k |d_kj|`, so its value lies within `|x_i| ± r_i`. Every draw's value at the sample
/// with the largest `|x_i| - r_i` is at least that large, and a sample whose `|x_i| + r_i` is smaller cannot
/// reach it: leaving it out changes no draw's peak, not even which of two equal values comes first. The
/// margins of 1e-12 cover the rounding of the sums, which is below 1e-15 of their size. A sample with a
/// non-finite number is always kept, for the full pass to judge.
fn candidates(rep: &[[f64; 7]], widest: &[f64; 6], out: &mut Vec<[f64; 7]>) {
    let reach =
        |row: &[f64; 7]| -> f64 { row[1..].iter().zip(widest).map(|(s, w)| s.abs() * w).sum() };
    let floor = rep
        .iter()
        .filter(|row| row.iter().all(|v| v.is_finite()))
        .map(|row| {
            let r = reach(row);
            row[0].abs() - r - 1e-12 * (row[0].abs() + r)
        })
        .fold(0.0, f64::max);
    out.clear();
    out.extend(rep.iter().filter(|row| {
        let top = (row[0].abs() + reach(row)) * (1.0 + 1e-12);
        // A NaN `top` keeps the row.
        top >= floor || top.is_nan()
    }));
}

/// The mean over `reps` of each rep resampled to `points`.
fn mean_curve(reps: &[Vec<f64>], points: usize) -> Vec<f64> {
    let n = reps.len().max(1) as f64;
    let mut mean = vec![0.0; points];
    for rep in reps {
        let last = rep.len().saturating_sub(1);
        let curve = crate::signal::normalise::resample(rep, 0, last, points);
        for (m, v) in mean.iter_mut().zip(curve) {
            *m += v / n;
        }
    }
    mean
}

/// The nominal linear parameters and the torques' slope along each, from one model call per parameter;
/// `None` when a moved parameter set would not be a real segment.
#[allow(clippy::type_complexity)]
fn sensitivities<E>(
    base: &SubjectParams,
    nominal: &RepTorques,
    model: &mut impl FnMut(&SubjectParams) -> Result<RepTorques, E>,
) -> Result<Option<([f64; 6], Vec<Vec<f64>>)>, E> {
    let pi0 = linear_parameters(base);
    let at = flatten(nominal);
    let mut slopes = Vec::with_capacity(6);
    for j in 0..6 {
        // Up by 10 %, or down where up would not be a segment (a centre of mass near its end).
        let moved = [0.1, -0.1].into_iter().find_map(|f| {
            let mut pi = pi0;
            let step = f * pi0[j];
            pi[j] += step;
            from_linear(base, &pi)
                .filter(|_| step != 0.0)
                .map(|p| (p, step))
        });
        let Some((moved, step)) = moved else {
            return Ok(None);
        };
        let there = flatten(&model(&moved)?);
        if there.len() != at.len() {
            return Ok(None);
        }
        slopes.push(there.iter().zip(&at).map(|(b, a)| (b - a) / step).collect());
    }
    Ok(Some((pi0, slopes)))
}

fn predict(nominal: &RepTorques, pi0: &[f64; 6], slopes: &[Vec<f64>], pi: &[f64; 6]) -> Vec<f64> {
    let mut v = flatten(nominal);
    for ((slope, p), p0) in slopes.iter().zip(pi).zip(pi0) {
        let d = p - p0;
        for (x, s) in v.iter_mut().zip(slope) {
            *x += s * d;
        }
    }
    v
}

/// Adds one draw's mean curve and peaks.
fn keep(out: &mut TrialDraws, reps: &RepTorques, points: usize) {
    let n = reps.torque.len().max(1) as f64;
    out.torque.extend(mean_curve(&reps.torque, points));
    out.peak_torque
        .push(reps.torque.iter().map(|r| signed_peak(r)).sum::<f64>() / n);
    out.peak_inertial
        .push(reps.inertial.iter().map(|r| signed_peak(r)).sum::<f64>() / n);
}

/// The central `interval` of `values` by linear interpolation between order statistics (type 7 of Hyndman
/// and Fan 1996, as R's and numpy's defaults).
pub fn central_interval(values: &mut [f64], interval: f64) -> (f64, f64) {
    if values.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    values.sort_by(f64::total_cmp);
    let at = |p: f64| {
        let h = (values.len() - 1) as f64 * p;
        let (lo, frac) = (h.floor() as usize, h - h.floor());
        let hi = (lo + 1).min(values.len() - 1);
        values[lo] + frac * (values[hi] - values[lo])
    };
    let tail = (1.0 - interval) / 2.0;
    (at(tail), at(1.0 - tail))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::settings::Cv;

    fn subject() -> SubjectParams {
        let seg = |l: f64, m: f64, c: f64, k: f64| SegmentParams {
            length_m: l,
            mass_kg: m,
            com_ratio: c,
            gyration_ratio: k,
        };
        SubjectParams {
            id: "s1".into(),
            sex: "male".into(),
            body_mass_kg: 77.0,
            upper_arm: seg(0.28, 2.09, 0.5772, 0.285),
            forearm: seg(0.352, 1.25, 0.4574, 0.276),
        }
    }

    fn settings(draws: usize, cv: Cv) -> Uncertainty {
        Uncertainty {
            draws,
            seed: 7,
            interval: 0.95,
            cv,
        }
    }

    /// The straight arm held still at θ: the shoulder's gravity torque is
    /// τ = g sin θ (m_u c_u L_u + m_f (L_u + c_f L_f) + M (L_u + L_f)), linear in each segment mass. With only
    /// the masses uncertain, τ's SD is g sin θ √((c_u L_u σ_u)² + ((L_u + c_f L_f) σ_f)²) with σ = cv·m·s_t,
    /// s_t = 0.98657 the SD of a standard normal truncated at ±3 (√(1 − 6φ(3)/(2Φ(3) − 1))).
    #[test]
    fn gravity_torque_spread_matches_its_closed_form() {
        let (g, theta, load) = (9.81, 60f64.to_radians(), 1.0);
        let base = subject();
        let cv = Cv {
            mass: 0.1,
            com_ratio: 0.0,
            gyration_ratio: 0.0,
        };
        let u = settings(4000, cv);
        let torque = |p: &SubjectParams| {
            let (a, f) = (&p.upper_arm, &p.forearm);
            g * theta.sin()
                * (a.mass_kg * a.com_ratio * a.length_m
                    + f.mass_kg * (a.length_m + f.com_ratio * f.length_m)
                    + load * (a.length_m + f.length_m))
        };
        // Two reps of a still arm: every sample the same torque.
        let draws = propagate(&base, &u, 5, |p| {
            let t = torque(p);
            Ok::<_, ()>(RepTorques {
                torque: vec![vec![t; 30], vec![t; 40]],
                inertial: vec![vec![0.0; 30], vec![0.0; 40]],
            })
        })
        .unwrap_or_default();
        assert_eq!(draws.draws(), 4000);
        let values = &draws.peak_torque;
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let sd = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let (a, f) = (&base.upper_arm, &base.forearm);
        let s_t = 0.98657;
        let expected_sd = g
            * theta.sin()
            * ((a.com_ratio * a.length_m * 0.1 * a.mass_kg * s_t).powi(2)
                + ((a.length_m + f.com_ratio * f.length_m) * 0.1 * f.mass_kg * s_t).powi(2))
            .sqrt();
        let nominal = torque(&base);
        // Standard errors with 4000 draws: the mean to 0.05 SD, the SD to about 1.1 %.
        assert!(
            (mean - nominal).abs() < 0.06 * expected_sd,
            "{mean} vs {nominal}"
        );
        assert!(
            (sd / expected_sd - 1.0).abs() < 0.04,
            "{sd} vs {expected_sd}"
        );
        // A normal's central 95 % is ±1.96 SD (truncation at 3 SD barely moves it).
        let (lo, hi) = central_interval(&mut values.clone(), 0.95);
        assert!((((hi - lo) / 2.0) / (1.96 * expected_sd) - 1.0).abs() < 0.06);
        // Every draw's curve is flat at that draw's torque.
        assert!(
            draws
                .curve(3)
                .iter()
                .all(|&v| (v - draws.peak_torque[3]).abs() < 1e-12)
        );
    }

    #[test]
    fn no_spread_reproduces_the_nominal_parameters_and_draws_repeat() {
        let base = subject();
        let none = settings(
            20,
            Cv {
                mass: 0.0,
                com_ratio: 0.0,
                gyration_ratio: 0.0,
            },
        );
        assert_eq!(draw_subject(&base, &none, 5), base);
        let some = settings(
            20,
            Cv {
                mass: 0.1,
                com_ratio: 0.05,
                gyration_ratio: 0.05,
            },
        );
        assert_eq!(draw_subject(&base, &some, 5), draw_subject(&base, &some, 5));
        assert_ne!(draw_subject(&base, &some, 5), draw_subject(&base, &some, 6));
        let other = SubjectParams {
            id: "s2".into(),
            ..base.clone()
        };
        assert_ne!(
            draw_subject(&base, &some, 5),
            draw_subject(&other, &some, 5)
        );
    }

    /// A two-link arm's torque with the forearm held horizontal and accelerating: g m_f c_f L_f plus
    /// (I_f + m_f c_f² L_f²) θ̈, affine in the forearm's linear parameters. Counting calls shows the affine path
    /// asks the model eight times; its draws match full calls to rounding.
    #[test]
    fn affine_models_take_eight_calls_and_match_full_calls() {
        let base = subject();
        let u = settings(
            50,
            Cv {
                mass: 0.1,
                com_ratio: 0.05,
                gyration_ratio: 0.05,
            },
        );
        let torque = |p: &SubjectParams, acc: f64| {
            let f = &p.forearm;
            let (m, c, k, l) = (f.mass_kg, f.com_ratio, f.gyration_ratio, f.length_m);
            9.81 * m * c * l + m * (k * k + c * c) * l * l * acc
        };
        let reps = |p: &SubjectParams| RepTorques {
            torque: vec![(0..20).map(|i| torque(p, i as f64 * 0.5)).collect()],
            inertial: vec![
                (0..20)
                    .map(|i| torque(p, i as f64 * 0.5) - torque(p, 0.0))
                    .collect(),
            ],
        };
        let mut calls = 0;
        let fast = propagate(&base, &u, 11, |p| {
            calls += 1;
            Ok::<_, ()>(reps(p))
        })
        .unwrap_or_default();
        assert_eq!(calls, 8);
        assert!(fast.affine);
        for k in 0..50 {
            let full = reps(&draw_subject(&base, &u, k));
            let peak = full.torque[0]
                .iter()
                .fold(0.0f64, |m, v| if v.abs() > m.abs() { *v } else { m });
            assert!(
                (fast.peak_torque[k] - peak).abs() < 1e-9 * peak.abs(),
                "draw {k}"
            );
            // The mean curve and the inertial peak too, against the draw's torques kept as a full call keeps them.
            let mut one = TrialDraws::default();
            keep(&mut one, &full, 11);
            for (a, b) in fast.curve(k).iter().zip(&one.torque) {
                assert!(
                    (a - b).abs() < 1e-9 * b.abs().max(1.0),
                    "draw {k}: {a} vs {b}"
                );
            }
            let inertial = one.peak_inertial[0];
            assert!(
                (fast.peak_inertial[k] - inertial).abs() < 1e-9 * inertial.abs().max(1.0),
                "draw {k}"
            );
        }
    }

    /// The interleaved pass gives each draw's peaks exactly as predicting the draw's torques in full and taking
    /// each rep's signed peak does, on reps of different lengths with a non-finite sample among them.
    #[test]
    fn interleaved_peaks_equal_the_full_prediction_bit_for_bit() {
        let base = subject();
        let u = settings(
            37,
            Cv {
                mass: 0.1,
                com_ratio: 0.05,
                gyration_ratio: 0.05,
            },
        );
        let wave = |n: usize, phase: f64| -> Vec<f64> {
            (0..n)
                .map(|i| (i as f64 * 0.37 + phase).sin() * 3.0)
                .collect()
        };
        let mut nominal = RepTorques {
            torque: vec![wave(17, 0.0), wave(23, 1.0), wave(5, 2.0)],
            inertial: vec![wave(17, 0.5), wave(23, 1.5), wave(5, 2.5)],
        };
        nominal.torque[1][4] = f64::NAN;
        let size = flatten(&nominal).len();
        let pi0 = linear_parameters(&base);
        let pis: Vec<[f64; 6]> = (1..u.draws)
            .map(|k| linear_parameters(&draw_subject(&base, &u, k)))
            .collect();
        // Steep slopes, where every sample may be a peak, and shallow ones, where most samples are left out
        // as unable to reach one; the third rep also has two samples of equal size at its peak.
        nominal.torque[2] = vec![1.0, -2.5, 2.5, 0.5, 2.0];
        for steepness in [1.0, 0.002] {
            let slopes: Vec<Vec<f64>> = (0..6)
                .map(|j| {
                    (0..size)
                        .map(|i| steepness * (((i * 7 + j * 13) % 11) as f64 - 5.0))
                        .collect()
                })
                .collect();
            let affine = Affine::new(&nominal, pi0, &slopes, 11);
            let mut fast = TrialDraws::default();
            affine.keep(&mut fast, &pis);
            assert_eq!(fast.draws(), pis.len());
            for (k, pi) in pis.iter().enumerate() {
                let full = unflatten(&nominal, &predict(&nominal, &pi0, &slopes, pi));
                let mut one = TrialDraws::default();
                keep(&mut one, &full, 11);
                assert_eq!(
                    fast.peak_torque[k].to_bits(),
                    one.peak_torque[0].to_bits(),
                    "draw {k}"
                );
                assert_eq!(
                    fast.peak_inertial[k].to_bits(),
                    one.peak_inertial[0].to_bits(),
                    "draw {k}"
                );
            }
            let widest: [f64; 6] = std::array::from_fn(|j| {
                pis.iter()
                    .fold(0.0, |m: f64, pi| m.max((pi[j] - pi0[j]).abs()))
            });
            let mut kept = Vec::new();
            candidates(&affine.rows[0][0], &widest, &mut kept);
            if steepness < 0.01 {
                assert!(kept.len() < 17 / 2, "{} of 17 samples kept", kept.len());
            } else {
                assert_eq!(kept.len(), 17);
            }
        }
    }

    /// A model with a term in m², as one that refits a device to the arm might have: the check on the first
    /// draw sees it, and every draw is computed in full.
    #[test]
    fn a_model_that_is_not_affine_is_run_for_every_draw() {
        let base = subject();
        let u = settings(
            30,
            Cv {
                mass: 0.1,
                com_ratio: 0.0,
                gyration_ratio: 0.0,
            },
        );
        let mut calls = 0;
        let draws = propagate(&base, &u, 5, |p| {
            calls += 1;
            let t = p.forearm.mass_kg.powi(2);
            Ok::<_, ()>(RepTorques {
                torque: vec![vec![t; 10]],
                inertial: vec![vec![0.0; 10]],
            })
        })
        .unwrap_or_default();
        // Nominal, first draw, six sensitivities, then draws 1..30 in full.
        assert_eq!(calls, 8 + 29);
        assert!(!draws.affine);
        for k in 0..30 {
            let m = draw_subject(&base, &u, k).forearm.mass_kg;
            assert!((draws.peak_torque[k] - m * m).abs() < 1e-12);
        }
    }

    #[test]
    fn linear_parameters_round_trip() {
        let base = subject();
        let back = from_linear(&base, &linear_parameters(&base));
        let back = back.unwrap_or_else(|| base.clone());
        for (a, b) in [
            (&back.upper_arm, &base.upper_arm),
            (&back.forearm, &base.forearm),
        ] {
            assert!((a.mass_kg - b.mass_kg).abs() < 1e-12);
            assert!((a.com_ratio - b.com_ratio).abs() < 1e-12);
            assert!((a.gyration_ratio - b.gyration_ratio).abs() < 1e-12);
        }
    }

    #[test]
    fn central_interval_interpolates_order_statistics() {
        let mut v: Vec<f64> = (0..=100).rev().map(f64::from).collect();
        let (lo, hi) = central_interval(&mut v, 0.9);
        assert!((lo - 5.0).abs() < 1e-12 && (hi - 95.0).abs() < 1e-12);
        let mut w = vec![1.0, 2.0];
        assert_eq!(central_interval(&mut w, 0.5), (1.25, 1.75));
    }
}
