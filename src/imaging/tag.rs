//! The printed pattern: one AprilTag of the tag36h11 family, its code bits taken from the
//! detector crate's family table (the reference family's published codes).

use kornia_apriltag::family::TagFamily;

use crate::error::{Error, Result};

/// Cells across the whole tag: a white ring, the black border, six data cells, the black
/// border, the white ring.
pub const TAG_CELLS: usize = 10;

/// Cells across the tag's outer black square, whose corners are the marker's corners.
pub const TAG_BLACK_CELLS: usize = 8;

/// One tag36h11 tag as a grid of cells, row 0 at the top seen from the front.
#[derive(Clone, Debug, PartialEq)]
pub struct TagPattern {
    /// The tag's id in the family.
    pub id: u16,
    /// Whether each cell (row, column) is black; the outer ring is white.
    pub black: [[bool; TAG_CELLS]; TAG_CELLS],
}

impl TagPattern {
    /// Tag `id` of tag36h11, laid out as the reference library's `apriltag_to_image` lays it
    /// out: bit i of the code (most significant first) is white at (bit_y[i], bit_x[i]) inside
    /// the black border. An error for an id the family does not have.
    pub fn tag36h11(id: u16) -> Result<TagPattern> {
        let family = TagFamily::tag36_h11()
            .map_err(|e| Error::Numerical { what: "tag36h11 family".into(), reason: e.to_string() })?;
        let code = *family.code_data.get(usize::from(id)).ok_or_else(|| Error::Numerical {
            what: format!("tag36h11 id {id}"),
            reason: format!("the family has ids 0 to {}", family.code_data.len() - 1),
        })?;
        let mut black = [[false; TAG_CELLS]; TAG_CELLS];
        for (r, row) in black.iter_mut().enumerate() {
            for (c, cell) in row.iter_mut().enumerate() {
                *cell = (1..=TAG_BLACK_CELLS).contains(&r) && (1..=TAG_BLACK_CELLS).contains(&c);
            }
        }
        let border_start = (TAG_CELLS - family.width_at_border) / 2;
        for i in 0..family.nbits {
            if code & (1 << (family.nbits - 1 - i)) != 0 {
                let (x, y) =
                    (family.bit_x[i] as usize + border_start, family.bit_y[i] as usize + border_start);
                black[y][x] = false;
            }
        }
        Ok(TagPattern { id, black })
    }

    /// Whether the tag is black at (row, column) in cell units from its top-left outer corner
    /// (the white ring starts at 0, the black square at 1); false outside the tag.
    pub fn is_black(&self, row: f64, col: f64) -> bool {
        if !(0.0..TAG_CELLS as f64).contains(&row) || !(0.0..TAG_CELLS as f64).contains(&col) {
            return false;
        }
        self.black[row as usize][col as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tag_zero_has_its_published_code() {
        // tag36h11 id 0 is 0xd7e00984b (the reference family's table); read its 36 data
        // cells back, most significant bit first, in the family's bit order.
        let tag = TagPattern::tag36h11(0).unwrap();
        let family = TagFamily::tag36_h11().unwrap();
        let mut code = 0u64;
        for i in 0..36 {
            let white = !tag.black[family.bit_y[i] as usize + 1][family.bit_x[i] as usize + 1];
            code = (code << 1) | u64::from(white);
        }
        assert_eq!(code, 0xd7e00984b);
        assert!((1..=8).all(|k| tag.black[1][k] && tag.black[8][k] && tag.black[k][1] && tag.black[k][8]));
        assert!((0..10).all(|k| !tag.black[0][k] && !tag.black[9][k] && !tag.black[k][0] && !tag.black[k][9]));
        assert!(TagPattern::tag36h11(587).is_err());
    }
}
