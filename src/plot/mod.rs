//! Figures 3–6, 8 and 9 of the paper, and a sweep's figures, as PNG files, one per panel, drawn
//! with plotters and a bundled font. Every law has one look (colour, dash, marker; see
//! [`style::law_look`]) in every figure, and legends sit beside the charts. Input is one
//! [`Recording`](crate::record::Recording) per run (a trajectory and its metadata, read from a
//! file or just simulated), or a sweep's binned rates; output is files in a directory,
//! nothing printed.

mod calibration;
mod corners;
pub(crate) mod fig3;
pub(crate) mod fig4;
pub(crate) mod fig5;
pub(crate) mod fig6;
pub(crate) mod fig8;
pub(crate) mod fig9;
mod figure;
mod image;
mod kinematic;
mod legend;
pub(crate) mod panels;
mod rates;
pub(crate) mod run;
pub(crate) mod selection;
mod series;
mod space;
mod stroke;
mod style;

pub use corners::{draw_corner_error, CornerCurve};
pub use figure::{draw_all, figure_of, wants};
pub use kinematic::{draw_kinematic, kinematic_file_name, KinematicCurves};
pub use rates::{draw_failure_map, draw_rate_chart, FailedRuns, RateBin, RateCurve};
pub use style::{law_look, run_label, run_look};
