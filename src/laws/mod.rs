//! The visual-servoing laws behind one interface.
//!
//! A law turns the (filtered) stereo pixels of the four marker corners into a feature
//! error e and its image Jacobian J_img = ∂e/∂V, V = [v; ω] the twist of the marker centre
//! in the base frame. One shared path ([`joint_path`]) multiplies by the robot Jacobian
//! J(q) of the marker centre and inverts: q̇_r = J_s⁺ ẋ_r. Every law uses only the
//! controller-side model: the (possibly wrong) camera model, the robot model, the marker.
//!
//! A new law is one new file implementing [`Law`] and one entry in [`registry::LAWS`]; a law
//! from outside the crate runs by name through [`extra::ExtraLaws`] (`examples/custom_law.rs`).

mod dvs25;
mod euler;
mod extra;
mod g6dvs;
mod ibvs;
mod joint_path;
mod layout;
mod pbvs;
pub mod registry;
mod sixdvs;
mod twist;
mod virtual_cameras;

use nalgebra::{DMatrix, DVector};

use crate::error::Result;
use crate::vision::{Marker, StereoObservation, StereoRig};

/// The error a law that needs two cameras gives on a mono rig.
pub fn mono_refusal(law: &str) -> crate::error::Error {
    crate::error::Error::Numerical {
        what: law.to_string(),
        reason: "needs a stereo rig (its features are built from both images); the rig is mono".into(),
    }
}

/// What every law may know: the controller's camera model and the marker geometry.
#[derive(Debug, Clone, Copy)]
pub struct LawContext<'a> {
    /// The controller's model of the stereo rig (f̂, T̂ in Test 2).
    pub rig: &'a StereoRig,
    /// The marker (corner positions in its frame).
    pub marker: &'a Marker,
}

/// One evaluation of a law.
#[derive(Debug, Clone, PartialEq)]
pub struct LawEval {
    /// The feature vector s (for recording).
    pub s: DVector<f64>,
    /// The error e = s − s_d (angles wrapped, or the law's own error).
    pub e: DVector<f64>,
    /// ∂e/∂V with V = [v; ω] of the marker centre in the base frame (n × 6).
    pub j_img: DMatrix<f64>,
    /// Corners the law could not use (lost in an image), 0-based.
    pub unused_corners: Vec<usize>,
}

/// How the shared path solves J_s q̇_r = ẋ_r for a law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inverse {
    /// J_s⁻¹ (a square, 6-feature law; eq. 21).
    Exact,
    /// Damped least squares with the controller's `pinv_damping` (a redundant law, e.g.
    /// IBVS's 16 × 6).
    Damped,
}

/// A copy of a law behind the trait object (a tracking run evaluates a second copy of its
/// law at the goal a moment earlier, for the goal's rate). Every `Clone` law has it.
pub trait LawClone {
    /// A boxed copy of this law, goal included.
    fn clone_law(&self) -> Box<dyn Law>;
}

impl<T: Law + Clone + 'static> LawClone for T {
    fn clone_law(&self) -> Box<dyn Law> {
        Box::new(self.clone())
    }
}

/// A boxed law copies itself (so a wrapper of one, as tests write, can derive `Clone`).
impl Clone for Box<dyn Law> {
    fn clone(&self) -> Self {
        self.clone_law()
    }
}

/// A visual-servoing law.
pub trait Law: LawClone + Send + Sync {
    /// Registry name: `6dvs`, `ibvs`, `pbvs`, `2.5dvs`, `g6dvs`.
    fn name(&self) -> &'static str;
    /// Number of features.
    fn dim(&self) -> usize;
    /// Fix the goal from the desired stereo pixels (seen by the real cameras at the goal).
    fn set_goal(&mut self, ctx: &LawContext, desired: &StereoObservation) -> Result<()>;
    /// Evaluate at the current pixels.
    fn evaluate(&self, ctx: &LawContext, current: &StereoObservation) -> Result<LawEval>;
    /// A typical magnitude of each feature (px, rad, m), to scale the sliding-mode terms.
    fn units(&self) -> DVector<f64>;
    /// How e is laid out for figures (blocks sharing a unit); one unitless block unless the
    /// law says else.
    fn feature_layout(&self) -> Vec<FeatureBlock> {
        vec![FeatureBlock::unitless(self.dim())]
    }
    /// The components of e that are angles wrapping at ±π (their difference between two
    /// nearby goals is wrapped, e.g. in a moving target's goal rate): those of the layout's
    /// blocks marked [`FeatureBlock::angles`], unless the law says else.
    fn angle_components(&self) -> Vec<usize> {
        self.feature_layout().into_iter().filter(|b| b.angles).flat_map(|b| b.indices).collect()
    }
    /// The index in s of the pitch β of a ZYX Euler-angle orientation feature, whose
    /// cos β = 0 is a singularity of the representation (not of the task); None for a law
    /// without Euler angles.
    fn euler_pitch_index(&self) -> Option<usize> {
        None
    }
    /// Whether the law needs two cameras (its features are built from both images, as the
    /// virtual orthogonal cameras are): a mono rig cannot run it.
    fn needs_stereo(&self) -> bool {
        false
    }
    /// How J_s is inverted: exactly for 6 features, damped otherwise, unless the law says
    /// else.
    fn inverse(&self) -> Inverse {
        if self.dim() == 6 {
            Inverse::Exact
        } else {
            Inverse::Damped
        }
    }
}
pub use dvs25::ReferencePoint;
pub use euler::{wrap_angle, zyx_angles};
pub use extra::ExtraLaws;
pub use g6dvs::{geodesic_error, HALF_TURN_BAND_RAD};
pub use ibvs::{interaction_into, stacked_pixels, Ibvs, Interaction, InteractionFrame};
pub use joint_path::{
    joint_reference, joint_reference_with, limit_speed, visual_jacobian, visual_jacobian_into, InverseScratch,
};
pub use layout::{FeatureBlock, DEG};
pub use pbvs::{rotation_vector_rate, theta_u_interaction, PbvsError};
pub use twist::camera_twist_map;
pub use virtual_cameras::VirtualCameras;
