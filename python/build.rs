//! The package data of the wheel, and one version for the crate and the package.
//!
//! Copies the checkout's `scenarios/` (the scenarios, their shared include files and the
//! sweep files) and `urdf/` into `$OUT_DIR/data/`, which maturin puts in the wheel as
//! `vs6d_sim/data/` (pyproject.toml: `include`, `from = "out-dir"`). The two folders keep
//! their places beside each other, so the files' relative paths (`include = "common.toml"`,
//! `urdf = "../urdf/tx90.urdf"`, a sweep's `base = "../test1_large_motion.toml"`) resolve in
//! the installed copy exactly as in the checkout, and the library loads them as files.
//!
//! It also fails the build when this crate's version is not the simulator crate's (the root
//! Cargo.toml): the wheel takes its version from this crate, `vs6d_sim.__version__` reports it
//! and summaries record the simulator's, so the three must be one.

use std::fs;
use std::path::{Path, PathBuf};

/// The folders of the checkout that the package carries.
const DATA: [&str; 2] = ["scenarios", "urdf"];

fn copy_tree(from: &Path, to: &Path) {
    fs::create_dir_all(to).unwrap_or_else(|e| panic!("{}: cannot create: {e}", to.display()));
    let entries = fs::read_dir(from).unwrap_or_else(|e| panic!("{}: cannot list: {e}", from.display()));
    for entry in entries {
        let path = entry.unwrap_or_else(|e| panic!("{}: cannot list: {e}", from.display())).path();
        let dest = to.join(path.file_name().expect("a listed entry has a name"));
        if path.is_dir() {
            copy_tree(&path, &dest);
        } else {
            fs::copy(&path, &dest)
                .unwrap_or_else(|e| panic!("cannot copy {} to {}: {e}", path.display(), dest.display()));
        }
    }
}

/// The `version` of the `[package]` table of a Cargo.toml (a line scan: the build script has
/// no TOML parser, and both manifests write it as `version = "…"`).
fn package_version(manifest: &Path) -> String {
    let text =
        fs::read_to_string(manifest).unwrap_or_else(|e| panic!("{}: cannot read: {e}", manifest.display()));
    let mut in_package = false;
    for line in text.lines().map(str::trim) {
        if line.starts_with('[') {
            in_package = line == "[package]";
        } else if let Some(value) =
            line.strip_prefix("version").and_then(|v| v.trim_start().strip_prefix('='))
        {
            if in_package {
                return value.trim().trim_matches('"').to_string();
            }
        }
    }
    panic!("{}: no version in [package]", manifest.display());
}

fn main() {
    let crate_dir = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let root = crate_dir.parent().expect("python/ is inside the checkout");
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it")).join("data");
    if out.exists() {
        // A file removed from the checkout leaves the wheel too.
        fs::remove_dir_all(&out).unwrap_or_else(|e| panic!("{}: cannot remove: {e}", out.display()));
    }
    for dir in DATA {
        copy_tree(&root.join(dir), &out.join(dir));
        println!("cargo:rerun-if-changed={}", root.join(dir).display());
    }

    let root_manifest = root.join("Cargo.toml");
    let simulator = package_version(&root_manifest);
    let binding = std::env::var("CARGO_PKG_VERSION").expect("cargo sets it");
    assert!(
        binding == simulator,
        "python/Cargo.toml has version {binding}, the simulator's Cargo.toml {simulator}: give both the same \
         version (the wheel and vs6d_sim.__version__ take python/Cargo.toml's)"
    );
    println!("cargo:rerun-if-changed={}", root_manifest.display());
    println!("cargo:rerun-if-changed=build.rs");
}
