//! The registered laws: name, how the paper writes it, its colour in figures, and how to
//! build it. A new law is one file and one entry in [`LAWS`]; every list of laws (scenario
//! validation, `--laws`, figures, tests) reads this table.

use serde::{Deserialize, Serialize};

use super::dvs25::{Dvs25, ReferencePoint};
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
    /// A law object with these settings.
    pub build: fn(&LawSettings) -> Box<dyn Law>,
}

/// The registered laws, in the paper's order.
pub const LAWS: &[LawEntry] = &[
    LawEntry {
        name: "6dvs",
        label: "6DVS",
        colour: [214, 39, 40],
        build: |s| Box::new(SixDvs::new(s.virtual_cameras)),
    },
    LawEntry {
        name: "ibvs",
        label: "IBVS",
        colour: [31, 119, 180],
        build: |s| Box::new(Ibvs::new(s.ibvs_interaction)),
    },
    LawEntry { name: "pbvs", label: "PBVS", colour: [44, 160, 44], build: |_| Box::new(Pbvs::new()) },
    LawEntry {
        name: "2.5dvs",
        label: "2.5DVS",
        colour: [148, 103, 189],
        build: |s| Box::new(Dvs25::new(s.dvs25_reference)),
    },
];

/// The registered law names, in the paper's order.
pub fn names() -> Vec<&'static str> {
    LAWS.iter().map(|l| l.name).collect()
}

/// The entry of the law called `name`.
pub fn entry(name: &str) -> Option<&'static LawEntry> {
    LAWS.iter().find(|l| l.name == name)
}

/// Per-law settings (scenario `[law_settings]` table).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LawSettings {
    /// 6DVS virtual cameras.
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
