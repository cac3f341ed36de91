//! Finite differences: central inside, second-order one-sided at the ends. NaN spreads to its neighbours.

pub fn first(x: &[f64], rate_hz: f64) -> Vec<f64> {
    let n = x.len();
    if n < 3 {
        return vec![f64::NAN; n];
    }
    let h = 1.0 / rate_hz;
    let mut d = vec![0.0; n];
    d[0] = (-3.0 * x[0] + 4.0 * x[1] - x[2]) / (2.0 * h);
    for i in 1..n - 1 {
        d[i] = (x[i + 1] - x[i - 1]) / (2.0 * h);
    }
    d[n - 1] = (3.0 * x[n - 1] - 4.0 * x[n - 2] + x[n - 3]) / (2.0 * h);
    d
}

pub fn second(x: &[f64], rate_hz: f64) -> Vec<f64> {
    let n = x.len();
    if n < 4 {
        return vec![f64::NAN; n];
    }
    let h2 = 1.0 / (rate_hz * rate_hz);
    let mut d = vec![0.0; n];
    d[0] = (2.0 * x[0] - 5.0 * x[1] + 4.0 * x[2] - x[3]) / h2;
    for i in 1..n - 1 {
        d[i] = (x[i + 1] - 2.0 * x[i] + x[i - 1]) / h2;
    }
    d[n - 1] = (2.0 * x[n - 1] - 5.0 * x[n - 2] + 4.0 * x[n - 3] - x[n - 4]) / h2;
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_on_quadratics_and_close_on_a_sine() {
        let rate = 100.0;
        let q: Vec<f64> = (0..50)
            .map(|i| 3.0 * (i as f64 / rate).powi(2) - 2.0 * i as f64 / rate)
            .collect();
        for (i, (d1, d2)) in first(&q, rate).iter().zip(second(&q, rate)).enumerate() {
            let t = i as f64 / rate;
            assert!((d1 - (6.0 * t - 2.0)).abs() < 1e-9, "{i}");
            assert!((d2 - 6.0).abs() < 1e-6, "{i}");
        }
        let s: Vec<f64> = (0..200).map(|i| (i as f64 / rate).sin()).collect();
        let d2 = second(&s, rate);
        assert!((d2[100] + 1f64.sin()).abs() < 1e-4);
    }
}
