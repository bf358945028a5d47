//! Equilibria of a law's kinematic flow in marker-pose space: where the law commands no
//! motion (V(x) = −J_img⁺ e = 0), found from systematic seeds, polished, classified by the
//! flow's linearisation, and described (residual, offset from the goal, view, reach).

pub mod classify;
pub mod flow;
pub mod polish;
pub mod report;
pub mod search;
pub mod seeds;
pub mod start_file;

pub use classify::{classify, Kind};
pub use flow::{retract, twist_between, Flow};
pub use polish::polish;
pub use report::{describe, Equilibrium, Reach};
pub use search::{find, SearchSettings};
pub use seeds::{seeds, Seed};
