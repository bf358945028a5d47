//! Writing an output file so that its final name only ever holds a complete file.

use std::path::{Path, PathBuf};

/// Write `bytes` to `path` through `path.partial` and a rename: an interrupted or failed
/// write leaves at most the `.partial` file (removed on error), never a truncated file
/// under the final name that a script would take for a result.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut partial = path.as_os_str().to_owned();
    partial.push(".partial");
    let partial = PathBuf::from(partial);
    let result = std::fs::write(&partial, bytes).and_then(|_| std::fs::rename(&partial, path));
    if result.is_err() {
        std::fs::remove_file(&partial).ok();
    }
    result
}
