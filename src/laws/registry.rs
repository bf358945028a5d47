//! The registered laws: name, how the paper writes it, its colour in figures, and how to
//! build it. A new law is one file and one entry in [`LAWS`]; every list of laws (scenario
//! validation, `--laws`, figures, tests) reads this table.

use serde::{Deserialize, Serialize};

use super::dvs25::{Dvs25, ReferencePoint};
use super::g6dvs::G6Dvs;
use super::ibvs::{Ibvs, Interaction};
use super::pbvs::Pbvs;
use super::sixdvs::SixDvs;
use super::virtual_cameras::VirtualCameras;
use super::Law;

/// One registered law.
#[derive(Debug, Clone, Copy)]
pub struct LawEntry {
    /// The name in scenario files, `--laws`, recordings and the summary.
    pub name: &'static str,
    /// The name as the paper writes it (figure legends and titles).
    pub label: &'static str,
    /// Its colour in every figure (RGB).
    pub colour: [u8; 3],
    /// Not one of the paper's laws (its claims are findings beyond the paper, and a claim
    /// about `all` laws means the paper's).
    pub beyond_paper: bool,
    /// A law object with these settings.
    pub build: fn(&LawSettings) -> Box<dyn Law>,
}

/// The registered laws: the paper's in its order, then those beyond it.
pub const LAWS: &[LawEntry] = &[
    LawEntry {
        name: "6dvs",
        label: "6DVS",
        colour: [214, 39, 40],
        beyond_paper: false,
        build: |s| Box::new(SixDvs::new(s.virtual_cameras)),
    },
    LawEntry {
        name: "ibvs",
        label: "IBVS",
        colour: [31, 119, 180],
        beyond_paper: false,
        build: |s| Box::new(Ibvs::new(s.ibvs_interaction)),
    },
    LawEntry {
        name: "pbvs",
        label: "PBVS",
        colour: [44, 160, 44],
        beyond_paper: false,
        build: |_| Box::new(Pbvs::new()),
    },
    LawEntry {
        name: "2.5dvs",
        label: "2.5DVS",
        colour: [148, 103, 189],
        beyond_paper: false,
        build: |s| Box::new(Dvs25::new(s.dvs25_reference)),
    },
    // 6DVS's X_s with a geodesic (θu) orientation error: orange, next to 6DVS's red.
    LawEntry {
        name: "g6dvs",
        label: "G6DVS",
        colour: [255, 127, 14],
        beyond_paper: true,
        build: |s| Box::new(G6Dvs::new(s.virtual_cameras)),
    },
];

/// The registered law names, the paper's first.
pub fn names() -> Vec<&'static str> {
    LAWS.iter().map(|l| l.name).collect()
}

/// The entry of the law called `name`.
pub fn entry(name: &str) -> Option<&'static LawEntry> {
    LAWS.iter().find(|l| l.name == name)
}

/// Whether `name` is a registered law beyond the paper's four.
pub fn is_beyond_paper(name: &str) -> bool {
    entry(name).is_some_and(|l| l.beyond_paper)
}

/// Per-law settings (scenario `[law_settings]` table).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LawSettings {
    /// 6DVS (and G6DVS) virtual cameras.
    pub virtual_cameras: VirtualCameras,
    /// IBVS interaction matrix choice.
    pub ibvs_interaction: Interaction,
    /// 2.5DVS reference point.
    pub dvs25_reference: ReferencePoint,
}

impl Default for LawSettings {
    fn default() -> Self {
        Self {
            virtual_cameras: VirtualCameras::default(),
            ibvs_interaction: Interaction::Current,
            dvs25_reference: ReferencePoint::Corner1,
        }
    }
}

/// Build the law called `name`, or None if no such law is registered.
pub fn build(name: &str, settings: &LawSettings) -> Option<Box<dyn Law>> {
    entry(name).map(|l| (l.build)(settings))
}
