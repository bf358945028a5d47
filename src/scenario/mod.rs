//! Scenario files: the TOML spec, loading with an optional shared include, validation
//! with file/line/field errors, and solving Table I pixels into marker poses and joint
//! configurations.

mod camera_spec;
mod catalog;
mod claim_spec;
mod drives;
mod faults;
pub use crate::field_check;
mod load;
mod paper;
mod record_spec;
mod solve;
mod source;
mod spec;
mod table_px;
mod timing;
mod validate;

pub use catalog::{is_kinematic, kinematic_files, scenario_files, SCENARIO_DIR};
pub use drives::{DriveRow, DrivesSpec, Sourced};
pub(crate) use load::field_at;
pub use load::{load, load_text};
pub use paper::{PaperScenario, PAPER, PAPER_SCENARIOS};
pub use record_spec::{RecordSpec, DEFAULT_IMAGE_EVERY};
pub use solve::{model_rig, solve, with_controller_lenses, Endpoint, Solved};
pub use source::Scenario;
pub use spec::ScenarioSpec;
pub use spec::{
    CameraErrorSpec, CameraModelVariant, ClaimSpec, ConvergenceSpec, DesiredPoseChoice, FaultSpec,
    LawVariantsSpec, NoiseSpec, Quad, RelativeSpec, TimingSpec,
};
pub use validate::{law_list_problem, validate};
