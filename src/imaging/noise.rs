//! Standard normal draws for the sensor's noise, one per pixel, fast: a table of the normal
//! quantiles at the midpoints of 4096 equally likely bins, indexed by 12 random bits.
//!
//! The bits of a pixel are a hash of the frame's key and the pixel's place (`SensorNoise`),
//! not the next draws of a sequence: any window of a frame then holds the very pixels the
//! whole frame holds there, so a detector may search a window of the frame around where it
//! last saw the tag and the recording still gets the whole frame, the same bits.
//!
//! The run's `Rng::gaussian` (polar Box–Muller with a portable logarithm) costs tens of
//! nanoseconds, and a 640 × 480 frame needs 307 200 draws. The table's draws are as
//! portable (the quantiles are computed with the same logarithm), keep the normal's first
//! two moments to a few parts in a thousand and cut its tails at ±3.7 σ, far below a grey
//! level's rounding at the noise levels a sensor has.

use super::spec::SensingSpec;
use crate::rng::ln_portable;
#[cfg(test)]
use crate::rng::Rng;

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
    #[cfg(test)]
    pub fn draw(&self, rng: &mut Rng) -> f64 {
        self.quantiles[(rng.next_u64() >> (64 - BITS)) as usize]
    }
}

impl Default for NormalTable {
    fn default() -> Self {
        NormalTable::new()
    }
}

/// The 64-bit finaliser of SplitMix64 (Steele, Lea and Flood's), a bijection that mixes
/// every input bit into every output bit.
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// SplitMix64's increment (2⁶⁴ over the golden ratio).
const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;

/// Bins drawn from one 64-bit hash: five of 12 bits.
const PER_WORD: u32 = 5;

/// The key of camera `camera`'s frame `frame` in the noise of a run seeded `seed`.
pub fn frame_key(seed: u64, frame: u64, camera: u64) -> u64 {
    mix64(mix64(seed.wrapping_mul(GOLDEN)) ^ mix64((frame << 1 | (camera & 1)).wrapping_add(1)))
}

/// Where a run of pixels starts: column `u0` of row `v` of a frame `width` wide whose noise is
/// keyed `key` ([`frame_key`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RowAt {
    /// The frame's key.
    pub key: u64,
    /// The frame's width (px).
    pub width: u32,
    /// The row.
    pub v: u32,
    /// The first column.
    pub u0: u32,
}

/// The sensor's shot and read noise of one frame, pixel by pixel: the pixel at column u and
/// row v of a frame `width` wide takes bin `(u mod 5)` of SplitMix64's draw number
/// `v·⌈width/5⌉ + ⌊u/5⌋ + 1` from the frame's key. The grey levels the scene's flat shades
/// become are tabulated per bin.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorNoise {
    normal: NormalTable,
    /// Variance of the shot noise per grey level (grey levels², 0: none).
    gain: f64,
    /// Read noise (grey levels).
    read: f64,
    /// Each flat shade and the grey level it becomes at each bin.
    flat: Vec<(f32, Box<[u8; 1 << BITS]>)>,
}

impl SensorNoise {
    /// The noise of `spec`, the shades `flat` (which most pixels have) tabulated.
    pub fn new(spec: &SensingSpec, flat: &[f32]) -> SensorNoise {
        let gain = if spec.full_well_e > 0.0 { f64::from(spec.white) / spec.full_well_e } else { 0.0 };
        let mut noise =
            SensorNoise { normal: NormalTable::new(), gain, read: spec.read_noise_dn, flat: Vec::new() };
        if noise.is_active() {
            noise.flat = flat
                .iter()
                .map(|&l| {
                    let sigma = noise.sigma_of(l);
                    let mut table = Box::new([0u8; 1 << BITS]);
                    for (t, z) in table.iter_mut().zip(&noise.normal.quantiles) {
                        *t = grey_level((f64::from(l) + sigma * z) as f32);
                    }
                    (l, table)
                })
                .collect();
        }
        noise
    }

    /// Whether the sensor adds any noise.
    pub fn is_active(&self) -> bool {
        self.gain != 0.0 || self.read != 0.0
    }

    fn sigma_of(&self, l: f32) -> f64 {
        (f64::from(l).max(0.0) * self.gain + self.read * self.read).sqrt()
    }

    /// The pixels from `at` on along its row, of grey levels `levels` before noise, with
    /// their noise, each rounded to its 8-bit grey level and appended to `out`.
    pub fn row_into(&self, at: RowAt, levels: &[f32], out: &mut Vec<u8>) {
        // Run by run of one level: most of a row is one flat shade, tabulated.
        let mut i = 0;
        while i < levels.len() {
            let l = levels[i];
            let run = levels[i..].iter().take_while(|x| x.to_bits() == l.to_bits()).count();
            self.flat_row_into(RowAt { u0: at.u0 + i as u32, ..at }, run, l, out);
            i += run;
        }
    }

    /// `n` pixels from `at` on along its row, all of the grey level `level` before noise, with
    /// their noise, as [`SensorNoise::row_into`] appends them.
    pub fn flat_row_into(&self, at: RowAt, n: usize, level: f32, out: &mut Vec<u8>) {
        if !self.is_active() {
            out.extend(std::iter::repeat_n(grey_level(level), n));
            return;
        }
        let Some(table) = self.table(level) else {
            let sigma = self.sigma_of(level);
            let (q, start) = (&self.normal.quantiles, out.len());
            out.resize(start + n, 0);
            return at
                .bins_into(&mut out[start..], |bin| grey_level((f64::from(level) + sigma * q[bin]) as f32));
        };
        let start = out.len();
        out.resize(start + n, 0);
        at.bins_into(&mut out[start..], |bin| table[bin]);
    }

    /// The grey levels the flat shade `l` becomes, one per bin, if tabulated.
    fn table(&self, l: f32) -> Option<&[u8; 1 << BITS]> {
        self.flat.iter().find(|(f, _)| f.to_bits() == l.to_bits()).map(|(_, t)| &**t)
    }
}

impl RowAt {
    /// The hash whose bins pixels u − u mod 5 … of this row take.
    fn word(&self, u: u32) -> u64 {
        let row = u64::from(self.v) * u64::from(self.width.div_ceil(PER_WORD)) + 1;
        mix64(self.key.wrapping_add((row + u64::from(u / PER_WORD)).wrapping_mul(GOLDEN)))
    }

    /// `pixels` from this column on, each `pixel` of its bin: the first hash's bins from
    /// u0's on, then whole hashes of five, then the rest.
    fn bins_into(&self, pixels: &mut [u8], pixel: impl Fn(usize) -> u8) {
        let bin = |w: u64, slot: u32| ((w >> (64 - BITS * (slot + 1))) & ((1 << BITS) - 1)) as usize;
        let first = self.u0 % PER_WORD;
        let head = (((PER_WORD - first) % PER_WORD) as usize).min(pixels.len());
        let w = self.word(self.u0);
        for (k, p) in pixels[..head].iter_mut().enumerate() {
            *p = pixel(bin(w, first + k as u32));
        }
        let mut u = self.u0 + head as u32;
        let mut chunks = pixels[head..].chunks_exact_mut(PER_WORD as usize);
        for chunk in &mut chunks {
            let w = self.word(u);
            for (slot, p) in chunk.iter_mut().enumerate() {
                *p = pixel(bin(w, slot as u32));
            }
            u += PER_WORD;
        }
        let w = self.word(u);
        for (k, p) in chunks.into_remainder().iter_mut().enumerate() {
            *p = pixel(bin(w, k as u32));
        }
    }
}

/// `x.round().clamp(0.0, 255.0) as u8` (halves away from zero, NaN to 0) without the call
/// `round` is on this target: the truncation and the fraction are exact for 0 < x < 255.
pub fn grey_level(x: f32) -> u8 {
    if x.is_nan() || x <= 0.0 {
        return 0;
    }
    if x >= 255.0 {
        return 255;
    }
    let whole = x as u32;
    (whole + u32::from(x - whole as f32 >= 0.5)) as u8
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

    #[test]
    fn keyed_pixels_have_the_sensor_spread_and_no_correlation() {
        let spec = SensingSpec { read_noise_dn: 2.0, ..SensingSpec::default() };
        let noise = SensorNoise::new(&spec, &[100.0]);
        let (width, rows) = (640u32, 300u32);
        let key = frame_key(3, 17, 0);
        let mut pixels = Vec::new();
        for v in 0..rows {
            noise.row_into(RowAt { key, width, v, u0: 0 }, &vec![100.0; width as usize], &mut pixels);
        }
        // Without the level's table: the same pixels.
        let untabulated = SensorNoise::new(&spec, &[]);
        let mut direct = Vec::new();
        for v in 0..rows {
            untabulated.row_into(RowAt { key, width, v, u0: 0 }, &vec![100.0; width as usize], &mut direct);
        }
        assert_eq!(pixels, direct);
        let x: Vec<f64> = pixels.iter().map(|&p| f64::from(p) - 100.0).collect();
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let var = x.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n;
        // σ² = 4 plus a grey level's rounding (1/12); σ(var) ≈ 0.016 over 192 000 pixels.
        assert!(mean.abs() < 0.02, "mean {mean}");
        assert!((var - 4.083).abs() < 0.1, "variance {var}");
        // Neighbours along a row (within and across a hash's five bins) and down a column.
        for (lag, what) in [(1usize, "column"), (5, "five columns"), (width as usize, "row")] {
            let c = x.iter().zip(&x[lag..]).map(|(a, b)| (a - mean) * (b - mean)).sum::<f64>()
                / (n - lag as f64)
                / var;
            assert!(c.abs() < 0.01, "correlation at one {what}: {c}");
        }
    }

    #[test]
    fn a_flat_run_is_the_row_of_its_level() {
        let spec = SensingSpec { full_well_e: 5000.0, read_noise_dn: 1.0, ..SensingSpec::default() };
        let noise = SensorNoise::new(&spec, &[90.0]);
        let key = frame_key(9, 4, 1);
        for (u0, n) in [(0, 640), (3, 1), (3, 2), (4, 9), (5, 5), (7, 13), (600, 40), (1, 0)] {
            let (mut flat, mut row) = (Vec::new(), Vec::new());
            let at = RowAt { key, width: 640, v: 17, u0 };
            noise.flat_row_into(at, n, 90.0, &mut flat);
            noise.row_into(at, &vec![90.0; n], &mut row);
            assert_eq!(flat, row, "u0 {u0}, n {n}");
        }
    }

    /// The reference: what the renderer wrote before `grey_level`.
    fn rounded(x: f32) -> u8 {
        x.round().clamp(0.0, 255.0) as u8
    }

    #[test]
    fn grey_levels_are_rounded_as_before_bit_for_bit() {
        // Every f32 within 64 representable steps of each half and whole number in
        // [−2, 258] but zero, the specials, and a million values spread over [−10, 300].
        for k in (-4..=516).filter(|k| *k != 0) {
            let centre = k as f32 / 2.0;
            let bits = centre.to_bits();
            for step in 0..=128u32 {
                let x = f32::from_bits(bits - 64 + step);
                assert_eq!(grey_level(x), rounded(x), "{x:e} ({:#x})", x.to_bits());
            }
        }
        let specials =
            [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, -0.0, 0.0, f32::MIN_POSITIVE, -f32::MIN_POSITIVE];
        for x in specials.into_iter().chain([0.49999997, 0.5, 254.49998, 254.5, 255.5, 1e-30]) {
            assert_eq!(grey_level(x), rounded(x), "{x:e}");
        }
        let mut rng = crate::rng::Rng::seeded(5);
        for _ in 0..1_000_000 {
            let x = ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 310.0 - 10.0) as f32;
            assert_eq!(grey_level(x), rounded(x), "{x:e}");
        }
    }
}
