//! Success rates with Wilson intervals, and percentiles.

/// The Wilson score interval at 95 % for `k` successes out of `n` (0..1); [0, 1] for n = 0.
/// It holds k / n, also where rounding would put a bound a hair inside it (k = n: upper 1).
pub fn wilson95(k: usize, n: usize) -> [f64; 2] {
    if n == 0 {
        return [0.0, 1.0];
    }
    let z = 1.959_963_984_540_054_f64;
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let denom = 1.0 + z * z / n;
    let centre = (p + z * z / (2.0 * n)) / denom;
    let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / denom;
    [(centre - half).clamp(0.0, p), (centre + half).clamp(p, 1.0)]
}

/// The q-quantile (0..1) of `values` by linear interpolation between order statistics;
/// None when empty.
pub fn percentile(values: &[f64], q: f64) -> Option<f64> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let pos = q * (v.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    Some(v[lo] + (v[hi] - v[lo]) * (pos - lo as f64))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_published_values() {
        // 8 of 10: [0.490, 0.943] (Wilson 1927; e.g. Newcombe 1998, Table I method 3).
        let [lo, hi] = wilson95(8, 10);
        assert!((lo - 0.4902).abs() < 1e-3 && (hi - 0.9433).abs() < 1e-3, "{lo} {hi}");
        let [lo, hi] = wilson95(0, 10);
        assert!(lo == 0.0 && (hi - 0.2775).abs() < 1e-3, "{hi}");
        assert_eq!(wilson95(0, 0), [0.0, 1.0]);
        // All or none: the interval still holds the rate, to the last bit.
        assert_eq!(wilson95(10, 10)[1], 1.0);
        assert_eq!(wilson95(0, 10)[0], 0.0);
        for n in 1..60 {
            for k in 0..=n {
                let ([lo, hi], p) = (wilson95(k, n), k as f64 / n as f64);
                assert!(lo <= p && p <= hi, "{k}/{n}: [{lo}, {hi}]");
            }
        }
    }

    #[test]
    fn percentiles_interpolate() {
        assert_eq!(percentile(&[3.0, 1.0, 2.0, 4.0], 0.5), Some(2.5));
        assert_eq!(percentile(&[1.0], 0.9), Some(1.0));
        assert_eq!(percentile(&[], 0.5), None);
    }
}
