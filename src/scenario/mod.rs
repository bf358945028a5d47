//! Scenario files: the TOML spec, loading with an optional shared include, validation
//! with file/line/field errors, and solving Table I pixels into marker poses and joint
//! configurations.

pub mod camera_spec;
pub mod catalog;
pub mod claim_spec;
pub mod faults;
pub use crate::field_check;
pub mod load;
pub mod paper;
pub mod solve;
pub mod source;
pub mod spec;
pub mod table_px;
pub mod timing;
pub mod validate;

pub use catalog::{scenario_files, SCENARIO_DIR};
pub use load::{load, load_text};
pub use paper::{PaperScenario, PAPER, PAPER_SCENARIOS};
pub use source::Scenario;
pub use spec::ScenarioSpec;
