//! The scenario files of a directory: what `golden`, the golden regression test and
//! `make` run when told nothing, found by listing the directory rather than from a list.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use toml_edit::ImDocument;

use crate::error::{Error, Result};

/// The directory the shipped scenarios live in, relative to the repository root.
pub const SCENARIO_DIR: &str = "scenarios";

/// Whether the TOML `text` is a kinematic scenario (`[plant] kind = "kinematic"`: a
/// free-flying camera, no arm; `crate::kinematic` runs it).
pub fn is_kinematic(text: &str) -> bool {
    let Ok(doc) = ImDocument::parse(text) else { return false };
    doc.get("plant").and_then(|p| p.get("kind")).and_then(|k| k.as_str()) == Some("kinematic")
}

/// Every arm scenario file directly in `dir` (sorted by name): the `*.toml` files that no
/// other file there names as its `include` (those, like `common.toml`, are shared parts, not
/// scenarios) and that are not kinematic ([`kinematic_files`]). A file that does not parse is
/// listed, so loading it reports the error.
pub fn scenario_files(dir: &Path) -> Result<Vec<PathBuf>> {
    Ok(all_files(dir)?.into_iter().filter(|(_, kinematic)| !kinematic).map(|(f, _)| f).collect())
}

/// Every kinematic scenario file directly in `dir` (sorted by name).
pub fn kinematic_files(dir: &Path) -> Result<Vec<PathBuf>> {
    Ok(all_files(dir)?.into_iter().filter(|(_, kinematic)| *kinematic).map(|(f, _)| f).collect())
}

/// The scenario files of `dir`, each with whether it is kinematic.
fn all_files(dir: &Path) -> Result<Vec<(PathBuf, bool)>> {
    let io = |cause| Error::Io { path: dir.to_path_buf(), cause };
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let path = entry.map_err(io)?.path();
        if path.is_file() && path.extension().is_some_and(|e| e == "toml") {
            files.push(path);
        }
    }
    files.sort();
    let mut included = BTreeSet::new();
    let mut kinematic = BTreeSet::new();
    for file in &files {
        let text = std::fs::read_to_string(file).map_err(|cause| Error::Io { path: file.clone(), cause })?;
        if is_kinematic(&text) {
            kinematic.insert(file.clone());
        }
        if let Some(rel) =
            ImDocument::parse(text).ok().and_then(|d| d.get("include")?.as_str().map(String::from))
        {
            included.insert(dir.join(rel));
        }
    }
    Ok(files
        .into_iter()
        .filter(|f| !included.contains(f))
        .map(|f| (f.clone(), kinematic.contains(&f)))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn included_files_are_not_scenarios() {
        let dir = std::env::temp_dir().join(format!("vs6d-catalog-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        std::fs::write(dir.join("shared.toml"), "[robot]\n").unwrap();
        std::fs::write(dir.join("b.toml"), "include = \"shared.toml\"\n").unwrap();
        std::fs::write(dir.join("a.toml"), "not = [toml\n").unwrap();
        std::fs::write(dir.join("notes.md"), "").unwrap();
        std::fs::write(dir.join("k.toml"), "[plant]\nkind = \"kinematic\"\n").unwrap();
        std::fs::write(dir.join("sub/c.toml"), "").unwrap();
        let names: Vec<_> = scenario_files(&dir)
            .unwrap()
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        let kinematic = kinematic_files(&dir).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(names, ["a.toml", "b.toml"]);
        assert_eq!(kinematic, [dir.join("k.toml")]);
    }

    #[test]
    fn the_shipped_scenarios_include_the_paper_tests() {
        let files = scenario_files(Path::new(SCENARIO_DIR)).unwrap();
        for paper in crate::scenario::PAPER_SCENARIOS {
            assert!(files.contains(&PathBuf::from(paper)), "{paper} not listed in {files:?}");
        }
        assert!(!files.iter().any(|f| f.ends_with("common.toml")));
    }
}
