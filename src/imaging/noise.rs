//! Standard normal draws for the sensor's noise, one per pixel, fast: a table of the normal
//! quantiles at the midpoints of 4096 equally likely bins, indexed by one 64-bit draw.
//!
//! The run's `Rng::gaussian` (polar Box–Muller with a portable logarithm) costs tens of
//! nanoseconds, and a 640 × 480 frame needs 307 200 draws. The table's draws are as
//! portable (the quantiles are computed with the same logarithm), keep the normal's first
//! two moments to a few parts in a thousand and cut its tails at ±3.7 σ, far below a grey
//! level's rounding at the noise levels a sensor has.

use crate::rng::{ln_portable, Rng};

/// log₂ of the table's bins.
const BITS: u32 = 12;

/// The standard normal quantile function Φ⁻¹(p), 0 < p < 1, by Acklam's rational
/// approximation without its refinement step (absolute error below 1e-8 in the central
/// region, 0.02425 ≤ p ≤ 0.97575, and about 1e-5 in the tails: a thousandth of a grey level's
/// rounding at any sensor noise).
fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_671_010_428_134,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] =
        [7.784_695_709_041_462e-3, 3.224_671_290_700_398e-1, 2.445_134_137_142_996, 3.754_408_661_907_416];
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    const P_LOW: f64 = 0.02425;
    if p < P_LOW {
        tail((-2.0 * ln_portable(p)).sqrt())
    } else if p > 1.0 - P_LOW {
        -tail((-2.0 * ln_portable(1.0 - p)).sqrt())
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// The table of standard normal draws.
#[derive(Clone, Debug, PartialEq)]
pub struct NormalTable {
    quantiles: Vec<f64>,
}

impl NormalTable {
    /// Φ⁻¹ at the midpoint of each of the 4096 bins.
    pub fn new() -> NormalTable {
        let n = 1usize << BITS;
        NormalTable { quantiles: (0..n).map(|i| normal_quantile((i as f64 + 0.5) / n as f64)).collect() }
    }

    /// One standard normal draw from `rng` (one 64-bit draw).
    pub fn draw(&self, rng: &mut Rng) -> f64 {
        self.quantiles[(rng.next_u64() >> (64 - BITS)) as usize]
    }
}

impl Default for NormalTable {
    fn default() -> Self {
        NormalTable::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_known_values() {
        // Φ⁻¹ at 0.5, 0.975 (1.959964), 0.001 (−3.090232), 0.9 (1.281552).
        assert_eq!(normal_quantile(0.5), 0.0);
        assert!((normal_quantile(0.975) - 1.959_963_985).abs() < 1e-8);
        assert!((normal_quantile(0.001) + 3.090_232_306).abs() < 2e-5);
        assert!((normal_quantile(0.9) - 1.281_551_566).abs() < 1e-8);
    }

    #[test]
    fn draws_have_the_normal_moments() {
        let table = NormalTable::new();
        let mut rng = Rng::seeded(34);
        let n = 200_000;
        let draws: Vec<f64> = (0..n).map(|_| table.draw(&mut rng)).collect();
        let mean = draws.iter().sum::<f64>() / n as f64;
        let var = draws.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        // σ(mean) ≈ 0.0022, σ(std) ≈ 0.0016; the table's own std is 0.998.
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var.sqrt() - 1.0).abs() < 0.008, "std {}", var.sqrt());
        let beyond_2 = draws.iter().filter(|x| x.abs() > 2.0).count() as f64 / n as f64;
        assert!((beyond_2 - 0.0455).abs() < 0.003, "P(|x| > 2) = {beyond_2}");
    }
}
