//! The result of one table's `check()`: the field at fault (a dotted path from the top of
//! the scenario, e.g. `faults.occlusions_s.0`) and why, which `validate` locates in the file
//! that sets it.

/// A table's verdict: `Err((field, reason))` names the first field at fault.
pub type FieldCheck = std::result::Result<(), (String, String)>;

/// The failure of `field` for `reason`.
pub fn fail(field: &str, reason: impl Into<String>) -> FieldCheck {
    Err((field.to_string(), reason.into()))
}

/// `v` must be a finite number above zero.
pub fn positive(field: &str, v: f64) -> FieldCheck {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        fail(field, format!("must be a positive number, got {v}"))
    }
}

/// `v` must be a finite number, zero or above.
pub fn non_negative(field: &str, v: f64) -> FieldCheck {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        fail(field, format!("must be zero or positive, got {v}"))
    }
}

/// `v` must be a finite number.
pub fn finite(field: &str, v: f64) -> FieldCheck {
    if v.is_finite() {
        Ok(())
    } else {
        fail(field, format!("must be a finite number, got {v}"))
    }
}
