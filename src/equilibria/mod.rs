//! Equilibria of a law's kinematic flow in marker-pose space: where the law commands no
//! motion (V(x) = −J_img⁺ e = 0), found from systematic seeds, polished, classified by the
//! flow's linearisation, and described (residual, offset from the goal, view, reach).

mod classify;
mod flow;
mod polish;
mod report;
mod search;
mod seeds;
mod start_file;

pub use classify::{classify, Kind};
pub use flow::{retract, twist_between, Flow};
pub use polish::polish;
pub use report::{describe, same as same_pose, Equilibrium, Reach};
pub use search::{find, SearchSettings};
pub use seeds::{in_view, SYSTEMATIC_SEEDS};
pub use seeds::{seeds, Seed};
pub use start_file::{left_pixels, scenario_text, start_near, StartFile};
