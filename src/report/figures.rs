//! Which figure panels belong to which scenario, and what the paper calls them: the one
//! table the report reads. `make figures` draws Figs. 3–6, 8 and 9: the panels of Figs. 3–6
//! name their files (docs/outputs.md's panel table lists the same files, and a test holds the two
//! together); those of Figs. 8 and 9 (Sec. V) are mapped by file prefix, shown as drawn.

/// One panel of a paper figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Panel {
    /// The start of its file names, e.g. `fig3_2_`.
    pub prefix: &'static str,
    /// The paper's caption of the panel.
    pub caption: &'static str,
    /// The files `make figures` draws for it (empty where they are not known in advance).
    pub files: &'static [&'static str],
}

/// A paper figure and the scenario it comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FigureSource {
    /// The paper's name, e.g. `Fig. 3`.
    pub figure: &'static str,
    /// The start of every file of it, e.g. `fig3_`.
    pub prefix: &'static str,
    /// The scenario (results directory) it is drawn from: a file stem, or a stem prefix
    /// ending in `*`.
    pub scenario: &'static str,
    /// Its panels.
    pub panels: &'static [Panel],
}

const fn panel(prefix: &'static str, caption: &'static str, files: &'static [&'static str]) -> Panel {
    Panel { prefix, caption, files }
}

/// Every figure the report knows.
pub const FIGURES: &[FigureSource] = &[
    FigureSource {
        figure: "Fig. 3",
        prefix: "fig3_",
        scenario: "test1_large_motion",
        panels: &[
            panel("fig3_1_", "(1) 3D marker trajectories, all laws", &["fig3_1_cartesian_3d.png"]),
            panel(
                "fig3_2_",
                "(2) left-image trajectories",
                &[
                    "fig3_2_image_2.5dvs.png",
                    "fig3_2_image_6dvs.png",
                    "fig3_2_image_ibvs.png",
                    "fig3_2_image_pbvs.png",
                ],
            ),
            panel(
                "fig3_3_",
                "(3) feature errors",
                &[
                    "fig3_3_feature_errors_2.5dvs.png",
                    "fig3_3_feature_errors_6dvs.png",
                    "fig3_3_feature_errors_ibvs.png",
                    "fig3_3_feature_errors_pbvs.png",
                ],
            ),
            panel(
                "fig3_4_",
                "(4) pose errors",
                &[
                    "fig3_4_pose_errors_2.5dvs.png",
                    "fig3_4_pose_errors_6dvs.png",
                    "fig3_4_pose_errors_ibvs.png",
                    "fig3_4_pose_errors_pbvs.png",
                ],
            ),
        ],
    },
    FigureSource {
        figure: "Fig. 4",
        prefix: "fig4_",
        scenario: "test2_calibration_error",
        panels: &[
            panel(
                "fig4_1_",
                "(1) image trajectories, nominal vs erroneous camera model",
                &["fig4_1_image_6dvs.png", "fig4_1_image_ibvs.png", "fig4_1_image_pbvs.png"],
            ),
            panel(
                "fig4_2_",
                "(2) 3D trajectories, nominal vs erroneous",
                &[
                    "fig4_2_cartesian_3d_6dvs.png",
                    "fig4_2_cartesian_3d_ibvs.png",
                    "fig4_2_cartesian_3d_pbvs.png",
                ],
            ),
        ],
    },
    // Before Test 3's entry: its files also start with `fig5_`, and a file belongs to the
    // first entry whose prefix it has.
    FigureSource {
        figure: "Fig. 5 (found minimum)",
        prefix: "fig5_found_",
        scenario: "test3_found_local_minimum",
        panels: &[
            panel(
                "fig5_found_1_",
                "(1) image trajectories",
                &["fig5_found_1_image_6dvs.png", "fig5_found_1_image_ibvs.png"],
            ),
            panel(
                "fig5_found_2_",
                "(2) feature errors",
                &["fig5_found_2_feature_errors_6dvs.png", "fig5_found_2_feature_errors_ibvs.png"],
            ),
            panel(
                "fig5_found_3_",
                "(3) velocity components",
                &["fig5_found_3_velocity_6dvs.png", "fig5_found_3_velocity_ibvs.png"],
            ),
            panel(
                "fig5_found_4_",
                "(4) 3D trajectory",
                &["fig5_found_4_cartesian_3d_6dvs.png", "fig5_found_4_cartesian_3d_ibvs.png"],
            ),
        ],
    },
    FigureSource {
        figure: "Fig. 5",
        prefix: "fig5_",
        scenario: "test3_local_minima",
        panels: &[
            panel("fig5_1_", "(1) image trajectories", &["fig5_1_image_6dvs.png", "fig5_1_image_ibvs.png"]),
            panel(
                "fig5_2_",
                "(2) feature errors",
                &["fig5_2_feature_errors_6dvs.png", "fig5_2_feature_errors_ibvs.png"],
            ),
            panel(
                "fig5_3_",
                "(3) velocity components",
                &["fig5_3_velocity_6dvs.png", "fig5_3_velocity_ibvs.png"],
            ),
            panel(
                "fig5_4_",
                "(4) 3D trajectory",
                &["fig5_4_cartesian_3d_6dvs.png", "fig5_4_cartesian_3d_ibvs.png"],
            ),
        ],
    },
    FigureSource {
        figure: "Fig. 6",
        prefix: "fig6_",
        scenario: "test4_decoupling",
        panels: &[
            panel(
                "fig6_1_",
                "(1) desired pose",
                &["fig6_1_desired_pose_2.5dvs.png", "fig6_1_desired_pose_6dvs.png"],
            ),
            panel(
                "fig6_2_",
                "(2) pose errors",
                &["fig6_2_pose_errors_2.5dvs.png", "fig6_2_pose_errors_6dvs.png"],
            ),
            panel(
                "fig6_3_",
                "(3) 3D trajectory",
                &["fig6_3_cartesian_3d_2.5dvs.png", "fig6_3_cartesian_3d_6dvs.png"],
            ),
            panel(
                "fig6_4_",
                "(4) image trajectories of the reference points",
                &["fig6_4_image_reference_2.5dvs.png", "fig6_4_image_reference_6dvs.png"],
            ),
        ],
    },
    FigureSource {
        figure: "Fig. 8",
        prefix: "fig8_",
        scenario: "exp1_*",
        panels: &[
            panel("fig8_1_", "(1) 3D visual position (px), end-effector and target", &[]),
            panel("fig8_2_", "(2) 3D position (m) in Cartesian space", &[]),
            panel("fig8_3_", "(3) Euler angles (deg), end-effector and target", &[]),
        ],
    },
    FigureSource {
        figure: "Fig. 9",
        prefix: "fig9_",
        scenario: "exp2_*",
        panels: &[
            panel("fig9_a", "(a) position and orientation tracking", &[]),
            panel("fig9_b", "(b) the target is lost", &[]),
            panel("fig9_c", "(c) singularity avoidance", &[]),
            panel("fig9_d", "(d) table collision avoidance", &[]),
            panel("fig9_e", "(e) self-collision avoidance", &[]),
            panel("fig9_f", "(f) obstacle avoidance", &[]),
        ],
    },
];

impl FigureSource {
    /// Whether this figure is drawn from the scenario in results directory `stem`.
    pub fn is_of(&self, stem: &str) -> bool {
        match self.scenario.strip_suffix('*') {
            Some(prefix) => stem.starts_with(prefix),
            None => stem == self.scenario,
        }
    }

    /// Every file `make figures` draws for it, in panel order (the tests' view of the table).
    #[cfg(test)]
    pub fn expected_files(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.panels.iter().flat_map(|p| p.files.iter().copied())
    }
}

/// The figure of the scenario in results directory `stem`, if the paper has one.
pub fn figure_of(stem: &str) -> Option<&'static FigureSource> {
    FIGURES.iter().find(|f| f.is_of(stem))
}

/// The figure a file name belongs to, by its prefix.
pub fn source_of_file(file_name: &str) -> Option<&'static FigureSource> {
    FIGURES.iter().find(|f| file_name.starts_with(f.prefix))
}

/// The caption of a figure file: the paper's figure and panel (`Fig. 3 (2) left-image
/// trajectories`), or the figure alone for a panel the table does not name; None for a file
/// of no known figure.
pub fn caption_of(file_name: &str) -> Option<String> {
    let source = source_of_file(file_name)?;
    Some(match source.panels.iter().find(|p| file_name.starts_with(p.prefix)) {
        Some(p) => format!("{} {}", source.figure, p.caption),
        None => source.figure.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_paper_test_has_its_figure() {
        assert_eq!(figure_of("test1_large_motion").unwrap().figure, "Fig. 3");
        assert_eq!(figure_of("test4_decoupling").unwrap().figure, "Fig. 6");
        assert_eq!(figure_of("test3_local_minima").unwrap().figure, "Fig. 5");
        assert_eq!(figure_of("test3_found_local_minimum").unwrap().figure, "Fig. 5 (found minimum)");
        assert_eq!(
            source_of_file("fig5_found_1_image_ibvs.png").unwrap().scenario,
            "test3_found_local_minimum"
        );
        assert_eq!(source_of_file("fig5_1_image_ibvs.png").unwrap().scenario, "test3_local_minima");
        assert_eq!(figure_of("exp2_constraints").unwrap().figure, "Fig. 9");
        assert_eq!(figure_of("test1_realistic_camera"), None);
        assert_eq!(figure_of("uncalibrated_rig"), None);
    }

    #[test]
    fn captions_name_figure_and_panel() {
        assert_eq!(caption_of("fig3_2_image_6dvs.png").unwrap(), "Fig. 3 (2) left-image trajectories");
        assert_eq!(caption_of("fig8_9_new.png").unwrap(), "Fig. 8");
        assert_eq!(caption_of("other.png"), None);
    }

    #[test]
    fn every_file_starts_with_its_panel_and_figure_prefix() {
        for f in FIGURES {
            for p in f.panels {
                assert!(p.prefix.starts_with(f.prefix), "{}", p.prefix);
                for file in p.files {
                    assert!(file.starts_with(p.prefix) && file.ends_with(".png"), "{file}");
                }
            }
        }
    }

    /// docs/outputs.md's panel table and this one list the same files (the page's is checked
    /// against what `make figures` draws by scripts/check_figures.sh).
    #[test]
    fn the_table_lists_the_panels_the_outputs_page_names() {
        let readme =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/outputs.md")).unwrap();
        let mut named: Vec<&str> = readme
            .match_indices("results/figures/")
            .map(|(i, m)| &readme[i + m.len()..])
            .filter_map(|rest| rest.find(".png").map(|end| &rest[..end + 4]))
            .filter(|name| name.chars().all(|c| c.is_ascii_alphanumeric() || "_.-".contains(c)))
            // Figures whose files are not listed here (Figs. 8, 9) are shown as drawn.
            .filter(|name| source_of_file(name).is_some_and(|s| s.expected_files().next().is_some()))
            .collect();
        named.sort();
        named.dedup();
        let mut table: Vec<&str> = FIGURES.iter().flat_map(FigureSource::expected_files).collect();
        table.sort();
        assert_eq!(table, named);
    }
}
