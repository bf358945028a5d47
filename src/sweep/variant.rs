//! The swept values: one [`Variant`] per combination of the sweep file's `vary` lists, each
//! named in the CSV by what differs from the nominal run.

use super::spec::SweepFile;

/// One variant of every sample: the values of the swept parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variant {
    /// Camera model error scale.
    pub camera_error_scale: f64,
    /// Pixel noise σ (px).
    pub noise_px: f64,
    /// 6DVS's λ (m), None for the base's.
    pub lambda_m: Option<f64>,
    /// Camera latency (s), None for the base's.
    pub latency_s: Option<f64>,
}

impl Variant {
    /// Its name in the CSV: `nominal`, or the values that differ from it.
    pub fn name(&self) -> String {
        let mut parts = Vec::new();
        if self.camera_error_scale != 1.0 {
            parts.push(format!("e{}", self.camera_error_scale));
        }
        if self.noise_px != 0.0 {
            parts.push(format!("n{}", self.noise_px));
        }
        if let Some(l) = self.lambda_m {
            parts.push(format!("l{l}"));
        }
        if let Some(d) = self.latency_s {
            parts.push(format!("d{d}"));
        }
        if parts.is_empty() {
            "nominal".into()
        } else {
            parts.join("-")
        }
    }
}

/// Every combination of the swept values, in file order.
pub fn variants(sweep: &SweepFile) -> Vec<Variant> {
    let v = &sweep.spec.vary;
    let optional = |values: &[f64]| -> Vec<Option<f64>> {
        if values.is_empty() {
            vec![None]
        } else {
            values.iter().copied().map(Some).collect()
        }
    };
    let (lambdas, latencies) = (optional(&v.lambda_m), optional(&v.latency_s));
    let mut out = Vec::new();
    for &camera_error_scale in &v.camera_error_scale {
        for &noise_px in &v.noise_px {
            for &lambda_m in &lambdas {
                for &latency_s in &latencies {
                    out.push(Variant { camera_error_scale, noise_px, lambda_m, latency_s });
                }
            }
        }
    }
    out
}
