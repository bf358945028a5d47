//! The limits every run obeys, whichever way its duration is given (a scenario file, a
//! target path, `run --duration`): a leaf module, so that each of those can check against
//! the same numbers without importing the others.

/// The longest run a scenario may ask for (s): beyond it the step count and the recording
/// stop being a simulation and become a memory or time bomb.
pub const MAX_DURATION_S: f64 = 1e5;

/// The most physics steps one run may take (about 35 min of computing at ≈ 20 µs a loop step).
pub const MAX_PHYSICS_STEPS: f64 = 1e8;

/// The most trajectory samples one run may record (about 1 GB in memory).
pub const MAX_RECORDED_SAMPLES: f64 = 1e6;

/// Relative tolerance within which a period counts as a whole multiple of the physics step.
pub const MULTIPLE_TOLERANCE: f64 = 1e-9;
