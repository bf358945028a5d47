//! A law written outside the crate, run on Test 1 through the library's public API: a
//! position-based law that servoes marker corner 1 (not the centre, as PBVS does) along a
//! straight line, with the orientation error θu as PBVS has it. It is registered at run time
//! under its own name ([`ExtraLaws`]) and runs with the scenario's controller, plant, cameras,
//! metrics and claims unchanged — no file of the crate is edited.
//!
//! ```text
//! e     = [p₁ − p₁*; θu(R R*ᵀ)]            p₁ = corner 1 in the base frame
//! J_img = [ I  −[r]× ]                     r  = p₁ − c (c the marker centre, where the
//!         [ 0   J_θu ]                          twist V = [v; ω] is taken): ṗ₁ = v + ω × r
//! ```
//!
//! `cargo run --release --example custom_law`

use std::path::Path;

use anyhow::{bail, Context};
use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Vector3};
use vs6d_sim::batch::{self, Batch};
use vs6d_sim::laws::rotation_vector_rate;
use vs6d_sim::laws::ExtraLaws;
use vs6d_sim::laws::{FeatureBlock, DEG};
use vs6d_sim::laws::{Law, LawContext, LawEval};
use vs6d_sim::scenario::load;
use vs6d_sim::vision::{marker_pose_from_stereo, StereoObservation};

/// The name the law runs under (in the summary, the MCAP file name, the figures' legends).
const NAME: &str = "corner_pbvs";

/// Position-based servoing of marker corner 1.
#[derive(Debug, Clone, Default)]
struct CornerPbvs {
    goal: Option<Isometry3<f64>>,
}

impl Law for CornerPbvs {
    fn name(&self) -> &'static str {
        NAME
    }

    fn dim(&self) -> usize {
        6
    }

    fn set_goal(&mut self, ctx: &LawContext, desired: &StereoObservation) -> vs6d_sim::Result<()> {
        self.goal = Some(marker_pose_from_stereo(ctx.rig, ctx.marker, desired)?);
        Ok(())
    }

    fn evaluate(&self, ctx: &LawContext, current: &StereoObservation) -> vs6d_sim::Result<LawEval> {
        let goal = self.goal.as_ref().expect("set_goal before evaluate");
        let pose = marker_pose_from_stereo(ctx.rig, ctx.marker, current)?;
        let corner = ctx.marker.corners[0];
        let p1 = pose * nalgebra::Point3::from(corner);
        let p1_goal = goal * nalgebra::Point3::from(corner);
        let e_p: Vector3<f64> = p1 - p1_goal;
        let e_w = (pose.rotation * goal.rotation.inverse()).scaled_axis();
        let r = pose.rotation * corner;
        let s = DVector::from_iterator(6, p1.coords.iter().chain(e_w.iter()).copied());
        let e = DVector::from_iterator(6, e_p.iter().chain(e_w.iter()).copied());
        let mut j_img = DMatrix::zeros(6, 6);
        j_img.view_mut((0, 0), (3, 3)).copy_from(&Matrix3::identity());
        j_img.view_mut((0, 3), (3, 3)).copy_from(&(-r.cross_matrix()));
        j_img.view_mut((3, 3), (3, 3)).copy_from(&rotation_vector_rate(&e_w));
        Ok(LawEval { s, e, j_img, unused_corners: Vec::new() })
    }

    fn units(&self) -> DVector<f64> {
        DVector::from_vec(vec![0.01, 0.01, 0.01, 0.05, 0.05, 0.05])
    }

    fn feature_layout(&self) -> Vec<FeatureBlock> {
        vec![
            FeatureBlock::new("corner 1 error (mm)", 0, &["x", "y", "z"], 1000.0),
            FeatureBlock::new("θu error (deg)", 3, &["θu_x", "θu_y", "θu_z"], DEG).angles(),
        ]
    }
}

fn main() -> anyhow::Result<()> {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/test1_large_motion.toml");
    let scenario = load(&file).with_context(|| format!("loading {}", file.display()))?;
    let mut extra = ExtraLaws::new();
    extra.add(NAME, Box::new(CornerPbvs::default()))?;
    let laws = [NAME.to_string()];
    let planned = Batch::plan_selected(&scenario, Some(&laws))?;
    let summary = batch::run_with(&planned, &(), &extra)?;
    for run in &summary.runs {
        let m = &run.metrics;
        println!(
            "{} ({}) on {}: {}, final pixel error {:.3} px, {:.2} mm, {:.2}° after {} s{}",
            run.law,
            run.variant,
            scenario.spec.name,
            m.status.as_str(),
            m.final_error_px,
            m.final_position_error_mm,
            m.final_orientation_error_deg,
            scenario.spec.duration_s,
            m.convergence_time_s.map_or(String::new(), |t| format!(", converged at {t:.2} s")),
        );
    }
    let converged = summary.runs.iter().all(|r| r.metrics.status == vs6d_sim::sim::Status::Converged);
    println!("converged: {converged}");
    if !converged {
        bail!("{NAME} did not converge on Test 1");
    }
    Ok(())
}
