//! Figures 3–6 of the paper as PNG files, one per panel, drawn with plotters and a bundled
//! font. Input is [`PlotRun`], plain per-run data from a simulated trajectory (or a
//! recorded file); output is files in a directory, nothing printed.

pub mod fig3;
pub mod fig4;
pub mod fig5;
pub mod fig6;
pub mod figure;
pub mod image;
pub mod panels;
pub mod run;
pub mod series;
pub mod space;
pub mod style;

pub use fig3::draw_fig3;
pub use fig4::draw_fig4;
pub use fig5::draw_fig5;
pub use fig6::draw_fig6;
pub use figure::{draw_all, figure_of, wants};
pub use run::{PlotGoal, PlotRun};
