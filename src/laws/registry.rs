//! The registered laws: name, how the paper writes it, its colour in figures, how to build it
//! under a run's settings, and which setting its runs may vary. A new law is one file and one
//! entry in [`LAWS`].
//!
//! Every list of all laws reads this table: a scenario's default `laws` and their validation,
//! `run --laws`, `equilibria --law`, the sweep's law names, each figure's colours and labels,
//! and the tests that loop over every law. A paper figure's own selection (`plot::fig3::LAWS`
//! … `fig6::LAWS`: the laws that figure of the paper shows) and the claims' "the paper's four"
//! are selections, not lists of every law. A law from outside the crate is not in the table:
//! it runs by name through `extra::ExtraLaws`.

use serde::{Deserialize, Serialize};

use super::dvs25::{Dvs25, ReferencePoint};
use super::g6dvs::G6Dvs;
use super::ibvs::{Ibvs, Interaction, InteractionFrame};
use super::pbvs::{Pbvs, PbvsError};
use super::sixdvs::SixDvs;
use super::virtual_cameras::VirtualCameras;
use super::Law;
use crate::error::{Error, Result};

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
    /// The setting a scenario's `[law_variants]` may vary for this law's runs; None: its runs
    /// are the scenario's settings only.
    pub setting: Option<SettingAxis>,
}

/// One field of [`LawSettings`] that a law's runs may vary: a scenario lists the other values
/// under the same key in `[law_variants]`, and each becomes a run named by its value.
#[derive(Debug, Clone, Copy)]
pub struct SettingAxis {
    /// The key in `[law_settings]` and in `[law_variants]`, e.g. `ibvs_interaction`.
    pub key: &'static str,
    /// The value in force in these settings, as the scenario spells it (the run's name).
    pub value: fn(&LawSettings) -> String,
    /// These settings with the value spelled `value`; None for a value the setting has not.
    pub with: fn(&LawSettings, &str) -> Option<LawSettings>,
}

/// A setting value spelled as in the scenario file (its serde name).
fn spelled<T: Serialize>(v: &T) -> String {
    serde_json::to_value(v).ok().and_then(|j| j.as_str().map(str::to_string)).unwrap_or_default()
}

/// The value spelled `name`, read as the scenario file would.
fn parsed<T: serde::de::DeserializeOwned>(name: &str) -> Option<T> {
    serde_json::from_value(serde_json::Value::String(name.to_string())).ok()
}

impl SettingAxis {
    /// The runs' settings along this axis: `base` first (unnamed), then `base` with each of
    /// `values` (in order, named by it) that differs from `base`'s own. Values the setting
    /// has not are skipped (validation has rejected them).
    pub fn variants(&self, base: &LawSettings, values: &[String]) -> Vec<(Option<String>, LawSettings)> {
        let own = (self.value)(base);
        let others = values.iter().filter(|v| **v != own);
        std::iter::once((None, base.clone()))
            .chain(others.filter_map(|v| (self.with)(base, v).map(|s| (Some(v.clone()), s))))
            .collect()
    }
}

/// The registered laws: the paper's in its order, then those beyond it.
pub const LAWS: &[LawEntry] = &[
    LawEntry {
        name: "6dvs",
        label: "6DVS",
        colour: [214, 39, 40],
        beyond_paper: false,
        build: |s| Box::new(SixDvs::new(s.virtual_cameras)),
        setting: None,
    },
    LawEntry {
        name: "ibvs",
        label: "IBVS",
        colour: [31, 119, 180],
        beyond_paper: false,
        build: |s| Box::new(Ibvs::with_frame(s.ibvs_interaction, s.ibvs_interaction_frame)),
        setting: Some(SettingAxis {
            key: "ibvs_interaction",
            value: |s| spelled(&s.ibvs_interaction),
            with: |s, v| Some(LawSettings { ibvs_interaction: parsed(v)?, ..s.clone() }),
        }),
    },
    LawEntry {
        name: "pbvs",
        label: "PBVS",
        colour: [44, 160, 44],
        beyond_paper: false,
        build: |s| Box::new(Pbvs::with_error(s.pbvs_error)),
        setting: None,
    },
    LawEntry {
        name: "2.5dvs",
        label: "2.5DVS",
        colour: [148, 103, 189],
        beyond_paper: false,
        build: |s| Box::new(Dvs25::new(s.dvs25_reference)),
        setting: Some(SettingAxis {
            key: "dvs25_reference",
            value: |s| spelled(&s.dvs25_reference),
            with: |s, v| Some(LawSettings { dvs25_reference: parsed(v)?, ..s.clone() }),
        }),
    },
    // 6DVS's X_s with a geodesic (θu) orientation error: orange, next to 6DVS's red.
    LawEntry {
        name: "g6dvs",
        label: "G6DVS",
        colour: [255, 127, 14],
        beyond_paper: true,
        build: |s| Box::new(G6Dvs::new(s.virtual_cameras)),
        setting: None,
    },
];

/// The registered law names, the paper's first.
pub fn names() -> Vec<&'static str> {
    LAWS.iter().map(|l| l.name).collect()
}

/// The registered names as error messages list them: `6dvs, ibvs, …`.
pub fn known_list() -> String {
    names().join(", ")
}

/// The entry of the law called `name`.
pub fn entry(name: &str) -> Option<&'static LawEntry> {
    LAWS.iter().find(|l| l.name == name)
}

/// The paper's name of the law `name` (its label; the name itself when unknown).
pub fn label(name: &str) -> &str {
    entry(name).map_or(name, |e| e.label)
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
    /// PBVS's pose error: the marker's (the paper's) or the camera's (ViSP's).
    #[serde(skip_serializing_if = "is_marker_error")]
    pub pbvs_error: PbvsError,
    /// The twist in which IBVS holds L* constant: the marker's (default) or the cameras'
    /// (ViSP's).
    #[serde(skip_serializing_if = "is_marker_frame")]
    pub ibvs_interaction_frame: InteractionFrame,
}

fn is_marker_frame(f: &InteractionFrame) -> bool {
    *f == InteractionFrame::Marker
}

fn is_marker_error(e: &PbvsError) -> bool {
    *e == PbvsError::Marker
}

impl Default for LawSettings {
    fn default() -> Self {
        Self {
            virtual_cameras: VirtualCameras::default(),
            ibvs_interaction: Interaction::Current,
            dvs25_reference: ReferencePoint::Corner1,
            pbvs_error: PbvsError::Marker,
            ibvs_interaction_frame: InteractionFrame::Marker,
        }
    }
}

/// Build the law called `name`, or None if no such law is registered.
pub fn build(name: &str, settings: &LawSettings) -> Option<Box<dyn Law>> {
    entry(name).map(|l| (l.build)(settings))
}

/// [`build`], or [`Error::UnknownLaw`] naming the registered laws.
pub fn build_known(name: &str, settings: &LawSettings) -> Result<Box<dyn Law>> {
    build(name, settings).ok_or_else(|| Error::UnknownLaw { name: name.to_string(), known: known_list() })
}

/// The index in s of the Euler pitch of the law called `name` ([`Law::euler_pitch_index`]):
/// the law's own, the same under every setting (a test checks each setting axis), so a
/// trajectory, which does not carry its settings, is judged by it. None for a law without
/// Euler angles or not registered.
pub fn euler_pitch_index(name: &str) -> Option<usize> {
    build(name, &LawSettings::default())?.euler_pitch_index()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_setting_axis_names_each_other_value_once_and_keeps_the_base_first() {
        let axis = entry("ibvs").and_then(|l| l.setting).expect("IBVS varies its interaction matrix");
        let base = LawSettings::default();
        let values: Vec<String> = ["desired", "current", "mean", "nosuch"].map(String::from).to_vec();
        let runs = axis.variants(&base, &values);
        let names: Vec<Option<&str>> = runs.iter().map(|(n, _)| n.as_deref()).collect();
        assert_eq!(names, [None, Some("desired"), Some("mean")]);
        assert_eq!(runs[0].1, base);
        assert_eq!(runs[1].1.ibvs_interaction, Interaction::Desired);
        assert_eq!(runs[2].1, LawSettings { ibvs_interaction: Interaction::Mean, ..base });
    }

    #[test]
    fn every_axis_reads_back_the_value_it_spells() {
        for law in LAWS {
            let Some(axis) = law.setting else { continue };
            let base = LawSettings::default();
            let own = (axis.value)(&base);
            assert!(!own.is_empty(), "{}: {}", law.name, axis.key);
            assert_eq!((axis.with)(&base, &own).as_ref(), Some(&base), "{}", law.name);
        }
    }

    #[test]
    fn the_euler_pitch_and_the_angles_do_not_depend_on_a_setting() {
        let spellings = ["current", "desired", "mean", "corner1", "centre"].map(String::from);
        for law in LAWS {
            let Some(axis) = law.setting else { continue };
            for (_, settings) in axis.variants(&LawSettings::default(), &spellings) {
                let built = (law.build)(&settings);
                assert_eq!(built.euler_pitch_index(), euler_pitch_index(law.name), "{}", law.name);
                let plain = (law.build)(&LawSettings::default());
                assert_eq!(built.angle_components(), plain.angle_components(), "{}", law.name);
            }
        }
    }

    #[test]
    fn an_unknown_law_is_named_with_the_known_ones() {
        let e = build_known("nosuch", &LawSettings::default()).err().expect("not registered").to_string();
        assert!(e.contains("unknown law \"nosuch\"") && e.contains("6dvs, ibvs"), "{e}");
    }
}
