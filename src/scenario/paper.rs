//! The paper's tests as shipped scenario files: one list, [`PAPER`], that the Makefile's
//! `PAPER`, the report's README block and the tests read (a test holds the Makefile to it).

/// One of the paper's tests as a shipped scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PaperScenario {
    /// The scenario file, relative to the repository root.
    pub path: &'static str,
    /// The paper's test it reruns (1–4).
    pub test: u8,
    /// True when the file is the test as the paper sets it (Table I's pixels); false for a
    /// scenario built to show what the paper's test shows (Test 3 from a found IBVS minimum).
    pub table_i: bool,
}

impl PaperScenario {
    /// The file's stem (`test1_large_motion`), the name of its results directory.
    pub fn stem(&self) -> &'static str {
        let name = match self.path.rsplit_once('/') {
            Some((_, name)) => name,
            None => self.path,
        };
        name.strip_suffix(".toml").unwrap_or(name)
    }
}

/// Every scenario of the paper's tests, in the paper's order (Test 3 twice: Table I's start,
/// and the start near a found IBVS minimum): what `make figures` and `make report` run, and
/// what README's claims table and docs/findings.md are computed from.
pub const PAPER: [PaperScenario; 5] = [
    PaperScenario { path: "scenarios/test1_large_motion.toml", test: 1, table_i: true },
    PaperScenario { path: "scenarios/test2_calibration_error.toml", test: 2, table_i: true },
    PaperScenario { path: "scenarios/test3_local_minima.toml", test: 3, table_i: true },
    PaperScenario { path: "scenarios/test3_found_local_minimum.toml", test: 3, table_i: false },
    PaperScenario { path: "scenarios/test4_decoupling.toml", test: 4, table_i: true },
];

/// The scenario files of the paper's Tests 1–4 as the paper sets them (the entries of
/// [`PAPER`] with `table_i`), relative to the repository root, in the paper's order: what
/// `bench` times as the paper batch ("all four scenario files") and what the tests run when
/// told nothing.
pub const PAPER_SCENARIOS: [&str; 4] = table_i_paths();

const fn table_i_paths() -> [&'static str; 4] {
    let mut out = [""; 4];
    let (mut i, mut n) = (0, 0);
    while i < PAPER.len() {
        if PAPER[i].table_i {
            assert!(n < 4, "more than four Table I scenarios in PAPER");
            out[n] = PAPER[i].path;
            n += 1;
        }
        i += 1;
    }
    assert!(n == 4, "fewer than four Table I scenarios in PAPER");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_i_files_are_the_papers_four_tests_in_order() {
        assert_eq!(
            PAPER_SCENARIOS,
            [
                "scenarios/test1_large_motion.toml",
                "scenarios/test2_calibration_error.toml",
                "scenarios/test3_local_minima.toml",
                "scenarios/test4_decoupling.toml",
            ]
        );
        let tests: Vec<u8> = PAPER.iter().map(|p| p.test).collect();
        assert!(tests.windows(2).all(|w| w[0] <= w[1]), "{tests:?}");
        assert_eq!(PAPER[3].stem(), "test3_found_local_minimum");
    }
}
