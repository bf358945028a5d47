//! The pixel error of a recorded sample against a goal: the one measure of "how far from the
//! goal" that the metrics, the stall window and the early stop share.

use crate::sim::trajectory::Trajectory;

/// Max pixel error of a sample against a goal, both images; ∞ if a corner is not seen.
pub fn pixel_error(traj: &Trajectory, sample: usize, goal: usize) -> f64 {
    let s = &traj.samples[sample];
    let g = &traj.goals[goal];
    let mut worst: f64 = 0.0;
    for (cur, des) in [(&s.left_px, &g.left_px), (&s.right_px, &g.right_px)] {
        for (c, d) in cur.iter().zip(des) {
            match c {
                Some(c) => worst = worst.max((c.x - d.x).abs()).max((c.y - d.y).abs()),
                None => return f64::INFINITY,
            }
        }
    }
    worst
}
