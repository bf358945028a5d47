//! Figures 3–6, 8 and 9 of the paper as PNG files, one per panel, drawn with plotters and a bundled
//! font. Input is one [`Recording`](crate::record::Recording) per run (a trajectory and its
//! metadata, read from a file or just simulated); output is files in a directory, nothing
//! printed.

pub mod calibration;
pub(crate) mod fig3;
pub(crate) mod fig4;
pub(crate) mod fig5;
pub(crate) mod fig6;
pub(crate) mod fig8;
pub(crate) mod fig9;
pub mod figure;
pub mod image;
pub(crate) mod panels;
pub(crate) mod run;
pub(crate) mod selection;
pub mod series;
pub mod space;
pub mod style;

pub use figure::{draw_all, figure_of, wants};
