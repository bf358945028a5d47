//! Law names → law objects. A new law is one file and one line here.

use serde::{Deserialize, Serialize};

use super::dvs25::{Dvs25, ReferencePoint};
use super::ibvs::{Ibvs, Interaction};
use super::pbvs::Pbvs;
use super::sixdvs::SixDvs;
use super::virtual_cameras::VirtualCameras;
use super::Law;

/// The registered law names, in the paper's order.
pub const NAMES: [&str; 4] = ["6dvs", "ibvs", "pbvs", "2.5dvs"];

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
    Some(match name {
        "6dvs" => Box::new(SixDvs::new(settings.virtual_cameras)),
        "ibvs" => Box::new(Ibvs::new(settings.ibvs_interaction)),
        "pbvs" => Box::new(Pbvs::new()),
        "2.5dvs" => Box::new(Dvs25::new(settings.dvs25_reference)),
        _ => return None,
    })
}
