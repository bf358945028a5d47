//! Seeded pixel noise: Gaussian draws from [`Rng`], added to each projected corner.

use nalgebra::Vector2;

use crate::rng::Rng;

/// Gaussian pixel noise with optional quantisation, applied to each projected corner.
#[derive(Clone, Debug, PartialEq)]
pub struct PixelNoise {
    /// Standard deviation of the noise on u and on v, in pixels (0: no noise).
    pub sigma_px: f64,
    /// Round the noisy pixel to the nearest whole pixel, as a detector on a raw image would.
    pub round_to_pixel: bool,
    /// The generator the draws come from.
    pub rng: Rng,
}

impl PixelNoise {
    /// Noise of `sigma_px` pixels, optionally quantised, drawn from the sequence of `seed`.
    pub fn new(sigma_px: f64, round_to_pixel: bool, seed: u64) -> PixelNoise {
        PixelNoise { sigma_px, round_to_pixel, rng: Rng::seeded(seed) }
    }

    /// No noise and no rounding: `perturb` returns its input unchanged.
    pub fn none() -> PixelNoise {
        PixelNoise::new(0.0, false, 0)
    }

    /// The pixel as the detector reports it: with noise added, then rounded if asked.
    ///
    /// Two Gaussians are drawn whenever `sigma_px > 0`, so the sequence consumed does not
    /// depend on the pixel (nor on whether the caller later finds it outside the image).
    pub fn perturb(&mut self, pixel: &Vector2<f64>) -> Vector2<f64> {
        let mut noisy = *pixel;
        if self.sigma_px > 0.0 {
            noisy.x += self.sigma_px * self.rng.gaussian();
            noisy.y += self.sigma_px * self.rng.gaussian();
        }
        if self.round_to_pixel {
            noisy = noisy.map(f64::round);
        }
        noisy
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_sigma_is_identity() {
        let mut noise = PixelNoise::none();
        for p in [Vector2::new(0.1234567, 479.9999), Vector2::new(-3.0, 1e9)] {
            assert_eq!(noise.perturb(&p), p);
        }
        let mut seeded = PixelNoise::new(0.0, false, 99);
        assert_eq!(seeded.perturb(&Vector2::new(1.5, 2.5)), Vector2::new(1.5, 2.5));
    }

    #[test]
    fn rounding_gives_whole_pixels() {
        let mut noise = PixelNoise::new(0.7, true, 3);
        for _ in 0..100 {
            let p = noise.perturb(&Vector2::new(320.3, 240.6));
            assert_eq!(p, p.map(f64::round));
            assert!((p.x - 320.3).abs() < 6.0 && (p.y - 240.6).abs() < 6.0);
        }
    }
}
