//! Where the arms beside the TX90 are: `scripts/robots.sh` copies the UR5's and the Panda's URDFs
//! from PyPI's `example-robot-data` to `$VS6D_ROBOTS` (default `target/robots`).

use std::path::PathBuf;

/// The URDF cache `scripts/robots.sh` fills: `$VS6D_ROBOTS`, default `target/robots`.
pub fn robots_cache() -> PathBuf {
    std::env::var_os("VS6D_ROBOTS").map_or_else(|| PathBuf::from("target/robots"), PathBuf::from)
}

/// The arms the project measures and checks side by side, by label: the TX90 (shipped), the
/// UR5 and the Panda (in [`robots_cache`]; absent until `scripts/robots.sh` has run).
pub fn known_arms() -> Vec<(&'static str, PathBuf)> {
    let cache = robots_cache();
    vec![
        ("tx90", PathBuf::from("urdf/tx90.urdf")),
        ("ur5", cache.join("ur5_robot.urdf")),
        ("panda", cache.join("panda.urdf")),
    ]
}
