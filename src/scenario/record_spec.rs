//! The `[record]` table: what a run's recording keeps besides the samples.

use serde::{Deserialize, Serialize};

use super::field_check::{fail, FieldCheck};

/// Frames between two recorded images in images mode, when `[record]` does not say.
pub const DEFAULT_IMAGE_EVERY: u32 = 30;

/// `[record]`: how often images mode's rendered frames go into the recording.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RecordSpec {
    /// In images mode, every Nth camera frame (the first included) is kept for the recording,
    /// with the corners the detector found in it: 0 keeps none; unset, every
    /// [`DEFAULT_IMAGE_EVERY`]th. Points mode renders no image, so it refuses the field.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub image_every: Option<u32>,
}

impl RecordSpec {
    /// Whether the table says nothing (it is then left out of a written scenario).
    pub fn is_default(&self) -> bool {
        *self == RecordSpec::default()
    }

    /// The frame stride for a run whose frames are images (`images`): 0 when no frame is kept.
    pub fn image_stride(&self, images: bool) -> usize {
        match images {
            true => self.image_every.unwrap_or(DEFAULT_IMAGE_EVERY) as usize,
            false => 0,
        }
    }

    /// Images to keep only where frames are images (`images`).
    pub fn check(&self, images: bool) -> FieldCheck {
        if self.image_every.is_some() && !images {
            return fail(
                "record.image_every",
                "applies to images mode ([sensing] kind = \"images\"); points mode renders no image",
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stride_defaults_in_images_mode_and_is_zero_in_points_mode() {
        let unset = RecordSpec::default();
        assert_eq!(unset.image_stride(true), DEFAULT_IMAGE_EVERY as usize);
        assert_eq!(unset.image_stride(false), 0);
        let none = RecordSpec { image_every: Some(0) };
        assert_eq!(none.image_stride(true), 0);
        assert_eq!(RecordSpec { image_every: Some(3) }.image_stride(true), 3);
        assert!(unset.check(false).is_ok());
        assert_eq!(none.check(false).unwrap_err().0, "record.image_every");
        assert!(none.check(true).is_ok());
    }
}
