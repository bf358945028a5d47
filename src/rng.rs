//! A small seeded generator: xoshiro256** (from `rand_xoshiro`) with uniform and standard
//! normal draws, for pixel noise, frame drops and the randomised tests.
//!
//! The draws on top of the 64-bit words use IEEE-754 basic arithmetic only (`+ − × ÷ √`,
//! each correctly rounded), including the logarithm the Gaussian draw needs, which is
//! computed here rather than by `f64::ln`. So one seed gives the same bits of noise on every
//! IEEE-754 platform, whatever its maths library. That is all it promises: the rest of a run
//! (kinematics, rotations, the physics engine) calls `sin`, `cos`, `atan2`, `exp`, … from
//! the platform's maths library, so golden trajectories do depend on libm in their last
//! bits; that is why `record::golden` compares them with tolerances.

use rand_xoshiro::rand_core::{Rng as _, SeedableRng};
use rand_xoshiro::Xoshiro256StarStar;

/// A xoshiro256** generator seeded through SplitMix64 (Blackman & Vigna), with the uniform
/// and Gaussian draws the simulation takes from it.
#[derive(Clone, Debug, PartialEq)]
pub struct Rng {
    // rand_xoshiro's `seed_from_u64` fills the four state words with SplitMix64's first four
    // outputs, in order: the reference seeding, so the sequence is the published one.
    bits: Xoshiro256StarStar,
    // Box–Muller draws come in pairs; the second one waits here.
    spare_gaussian: Option<f64>,
}

impl Rng {
    /// A generator whose whole sequence is fixed by `seed`.
    ///
    /// ```
    /// use vs6d_sim::rng::Rng;
    /// let mut a = Rng::seeded(7);
    /// let mut b = Rng::seeded(7);
    /// assert_eq!(a.next_u64(), b.next_u64());
    /// ```
    pub fn seeded(seed: u64) -> Rng {
        Rng { bits: Xoshiro256StarStar::seed_from_u64(seed), spare_gaussian: None }
    }

    /// The next 64 random bits (xoshiro256**).
    pub fn next_u64(&mut self) -> u64 {
        self.bits.next_u64()
    }

    /// A uniform draw in [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal draw N(0, 1) (Box–Muller, Marsaglia's polar form).
    pub fn gaussian(&mut self) -> f64 {
        if let Some(g) = self.spare_gaussian.take() {
            return g;
        }
        loop {
            let x = 2.0 * self.uniform() - 1.0;
            let y = 2.0 * self.uniform() - 1.0;
            let r2 = x * x + y * y;
            if r2 > 0.0 && r2 < 1.0 {
                let scale = (-2.0 * ln_portable(r2) / r2).sqrt();
                self.spare_gaussian = Some(y * scale);
                return x * scale;
            }
        }
    }
}

/// Natural logarithm of a positive, finite, normal `x` from basic arithmetic only.
///
/// x = m·2^e with m in [√½, √2); ln m = 2·atanh(s), s = (m − 1)/(m + 1), |s| < 0.172, whose
/// odd series reaches double precision in 13 terms.
pub(crate) fn ln_portable(x: f64) -> f64 {
    debug_assert!(x.is_normal() && x > 0.0, "ln_portable needs a positive normal number");
    let bits = x.to_bits();
    let mut e = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let mut term = s;
    let mut sum = 0.0;
    for k in 0..13 {
        sum += term / (2 * k + 1) as f64;
        term *= s2;
    }
    2.0 * sum + e as f64 * std::f64::consts::LN_2
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    // proptest's prelude exports rand's `Rng` trait; this module means ours.
    use super::Rng;

    #[test]
    fn same_seed_gives_same_draws() {
        let mut a = Rng::seeded(42);
        let mut b = Rng::seeded(42);
        for _ in 0..1000 {
            assert_eq!(a.next_u64(), b.next_u64());
            assert_eq!(a.gaussian().to_bits(), b.gaussian().to_bits());
        }
        let mut c = Rng::seeded(43);
        assert_ne!(Rng::seeded(42).next_u64(), c.next_u64());
    }

    #[test]
    fn sequence_matches_an_independent_implementation() {
        // Reference values from a separate Python transcription of SplitMix64 seeding,
        // xoshiro256** and the polar method (with the platform's log): a change of algorithm,
        // word order or draw order shows up here.
        assert_eq!(rand_xoshiro::SplitMix64::seed_from_u64(0).next_u64(), 0xE220_A839_7B1D_CDAF);
        let mut rng = Rng::seeded(0);
        for expected in [0x99EC_5F36_CB75_F2B4, 0xBF6E_1F78_4956_452A, 0x1A5F_849D_4933_E6E0] {
            assert_eq!(rng.next_u64(), expected);
        }
        let mut rng = Rng::seeded(1234);
        for expected in [0.3915523971265856, 0.7594519339475665, -0.23144399375486077, -1.4037922500548898] {
            let g = rng.gaussian();
            assert!((g - expected).abs() < 1e-15, "{g} vs {expected}");
        }
    }

    #[test]
    fn gaussian_moments_are_standard() {
        let mut rng = Rng::seeded(2024);
        let n = 10_000;
        let draws: Vec<f64> = (0..n).map(|_| rng.gaussian()).collect();
        let mean = draws.iter().sum::<f64>() / n as f64;
        let var = draws.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        // 3σ bounds: σ(mean) = 0.01, σ(std) ≈ 0.007.
        assert!(mean.abs() < 0.03, "mean {mean}");
        assert!((var.sqrt() - 1.0).abs() < 0.025, "std {}", var.sqrt());
    }

    #[test]
    fn uniform_is_in_unit_interval() {
        let mut rng = Rng::seeded(5);
        let mean = (0..10_000)
            .map(|_| {
                let u = rng.uniform();
                assert!((0.0..1.0).contains(&u));
                u
            })
            .sum::<f64>()
            / 10_000.0;
        assert!((mean - 0.5).abs() < 0.01, "mean {mean}");
    }

    proptest! {
        #[test]
        fn ln_portable_matches_std(x in 1e-300f64..1e300) {
            let err = (ln_portable(x) - x.ln()).abs();
            prop_assert!(err <= 4.0 * f64::EPSILON * x.ln().abs().max(1.0), "x {x} err {err}");
        }

        #[test]
        fn ln_portable_near_one(x in 0.5f64..2.0) {
            prop_assert!((ln_portable(x) - x.ln()).abs() < 4e-16);
        }
    }
}
