//! The paper's four tests as shipped scenario files.

/// The scenario files of the paper's Tests 1–4 (docs/scenarios.md), relative to the repository
/// root, in the paper's order: what `golden`, `bench` and the tests run when told nothing.
pub const PAPER_SCENARIOS: [&str; 4] = [
    "scenarios/test1_large_motion.toml",
    "scenarios/test2_calibration_error.toml",
    "scenarios/test3_local_minima.toml",
    "scenarios/test4_decoupling.toml",
];
