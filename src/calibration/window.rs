//! The sliding window of point pairs the fit is made over.

use std::collections::VecDeque;

use nalgebra::Vector3;

/// One point seen two ways at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointPair {
    /// The exposure time of the frame it comes from (s).
    pub t: f64,
    /// The point in the base frame, from the controller's FK (m).
    pub base: Vector3<f64>,
    /// The point triangulated in the left camera frame through the model's stereo geometry (m).
    pub camera: Vector3<f64>,
}

/// The pairs of the last `window_s` seconds, oldest first, each weighted by its recency.
#[derive(Debug, Clone, PartialEq)]
pub struct PairWindow {
    window_s: f64,
    forget_s: f64,
    pairs: VecDeque<PointPair>,
}

impl PairWindow {
    /// An empty window keeping `window_s` seconds, weighting by exp(−age / `forget_s`).
    pub fn new(window_s: f64, forget_s: f64) -> PairWindow {
        PairWindow { window_s, forget_s, pairs: VecDeque::new() }
    }

    /// Add pairs (in time order) and drop those older than the window before `now`.
    pub fn push(&mut self, now: f64, pairs: impl IntoIterator<Item = PointPair>) {
        self.pairs.extend(pairs);
        while self.pairs.front().is_some_and(|p| now - p.t > self.window_s) {
            self.pairs.pop_front();
        }
    }

    /// The number of pairs in the window.
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// Whether the window holds no pairs.
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// The base points, the camera points and their weights exp(−(now − tᵢ) / forget_s).
    pub fn fit_data(&self, now: f64) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>, Vec<f64>) {
        let base = self.pairs.iter().map(|p| p.base).collect();
        let camera = self.pairs.iter().map(|p| p.camera).collect();
        let weights = self.pairs.iter().map(|p| (-(now - p.t).max(0.0) / self.forget_s).exp()).collect();
        (base, camera, weights)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn old_pairs_leave_and_recent_ones_weigh_more() {
        let mut w = PairWindow::new(1.0, 0.5);
        let pair = |t: f64| PointPair { t, base: Vector3::x() * t, camera: Vector3::y() * t };
        w.push(0.0, [pair(0.0)]);
        w.push(0.6, [pair(0.6)]);
        assert_eq!(w.len(), 2);
        w.push(1.2, [pair(1.2)]);
        assert_eq!(w.len(), 2, "the pair of t = 0 is 1.2 s old");
        let (base, _, weights) = w.fit_data(1.2);
        assert_eq!(base[0], Vector3::x() * 0.6);
        assert!((weights[0] - (-1.2f64).exp()).abs() < 1e-15 && weights[1] == 1.0);
    }
}
