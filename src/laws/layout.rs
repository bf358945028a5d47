//! How a law's error e is laid out for people: blocks of components that share a unit, with
//! names and the factor to the plotted unit. Each law says its own (see [`Law::feature_layout`](super::Law::feature_layout)).

/// One block of components of a law's error e that share a unit.
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureBlock {
    /// Axis label with unit, e.g. `X_s error (px)`.
    pub axis: String,
    /// Indices into e.
    pub indices: Vec<usize>,
    /// Legend name of each component.
    pub names: Vec<String>,
    /// Factor from e's unit to the plotted unit (e.g. rad → deg).
    pub scale: f64,
    /// The components are (u, v) pairs of the marker corners, drawn in the corners' colours.
    pub corner_pairs: bool,
    /// The components are angles (rad) on (−π, π]: a difference between two nearby values
    /// that comes out larger than π has wrapped ([`Law::angle_components`](super::Law::angle_components)).
    pub angles: bool,
}

/// Degrees per radian, the usual `scale` of an angle block.
pub const DEG: f64 = 180.0 / std::f64::consts::PI;

impl FeatureBlock {
    /// The block of components `start …` named `names`, in a unit `scale` away from e's.
    pub fn new(axis: &str, start: usize, names: &[&str], scale: f64) -> FeatureBlock {
        FeatureBlock {
            axis: axis.to_string(),
            indices: (start..start + names.len()).collect(),
            names: names.iter().map(|s| s.to_string()).collect(),
            scale,
            corner_pairs: false,
            angles: false,
        }
    }

    /// The same block, its components marked as corner (u, v) pairs.
    pub fn corner_pairs(self) -> FeatureBlock {
        FeatureBlock { corner_pairs: true, ..self }
    }

    /// The same block, its components marked as angles that wrap at ±π.
    pub fn angles(self) -> FeatureBlock {
        FeatureBlock { angles: true, ..self }
    }

    /// `n` components `e1 … en` in the law's own units: the layout of a law that says nothing.
    pub fn unitless(n: usize) -> FeatureBlock {
        let names: Vec<String> = (1..=n).map(|k| format!("e{k}")).collect();
        FeatureBlock {
            axis: "e (law units)".into(),
            indices: (0..n).collect(),
            names,
            scale: 1.0,
            corner_pairs: false,
            angles: false,
        }
    }
}
