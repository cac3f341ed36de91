//! Winter's residual analysis: the RMS residual between a signal and its filtered self falls with the cutoff
//! until only noise passes; a straight line fitted to that noise tail, extended to 0 Hz, gives the noise RMS, and
//! the chosen cutoff is where the residual curve comes down to that level (Winter, 4th ed., 3.4.4.3).

use super::butterworth::LowPass;

/// Cutoffs tried, Hz: 0.5 Hz steps from 1 Hz up to 0.4 of the sampling rate (at most 20 Hz).
fn candidates(rate_hz: f64) -> Vec<f64> {
    let top = (0.4 * rate_hz).min(20.0);
    (2..)
        .map(|k| 0.5 * k as f64)
        .take_while(|f| *f <= top)
        .collect()
}

fn rms_residual(signals: &[&[f64]], filter: &LowPass) -> f64 {
    let (mut sum, mut count) = (0.0, 0usize);
    for s in signals {
        let mut f = s.to_vec();
        filter.apply(&mut f);
        for (a, b) in s.iter().zip(&f) {
            if a.is_finite() && b.is_finite() {
                sum += (a - b) * (a - b);
                count += 1;
            }
        }
    }
    if count == 0 {
        f64::NAN
    } else {
        (sum / count as f64).sqrt()
    }
}

/// The cutoff Winter's method picks for these signals (pooled), or `None` when it cannot tell.
pub fn choose_cutoff(signals: &[&[f64]], rate_hz: f64, order: u32) -> Option<f64> {
    let fcs = candidates(rate_hz);
    if fcs.len() < 6 {
        return None;
    }
    let residuals: Vec<f64> = fcs
        .iter()
        .map(|&fc| rms_residual(signals, &LowPass::new(order, fc, rate_hz)))
        .collect();
    if residuals.iter().any(|r| !r.is_finite()) {
        return None;
    }
    // The noise tail: the upper half of the cutoffs tried.
    let tail = fcs.len() / 2;
    let (xs, ys) = (&fcs[tail..], &residuals[tail..]);
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    let intercept = my - sxy / sxx * mx;
    if intercept <= 0.0 {
        return None;
    }
    // The lowest cutoff whose residual is down to the noise level, interpolated between the steps tried.
    for i in 1..fcs.len() {
        if residuals[i] <= intercept {
            let (r0, r1) = (residuals[i - 1], residuals[i]);
            let t = if r0 > r1 {
                (r0 - intercept) / (r0 - r1)
            } else {
                0.0
            };
            return Some(fcs[i - 1] + t * (fcs[i] - fcs[i - 1]));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn picks_a_cutoff_between_the_signal_and_the_noise() {
        // A 0.5 Hz movement plus white noise: the chosen cutoff must pass the movement and stop most noise.
        let rate = 100.0;
        let mut state = 12345u64;
        let mut noise = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.002
        };
        let x: Vec<f64> = (0..1000)
            .map(|i| 0.3 * (2.0 * std::f64::consts::PI * 0.5 * i as f64 / rate).sin() + noise())
            .collect();
        let fc = choose_cutoff(&[&x], rate, 4).expect("a cutoff");
        assert!((1.0..10.0).contains(&fc), "{fc}");
    }
}
