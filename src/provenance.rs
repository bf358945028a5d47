//! What produced a result: crate version, git revision (and whether the tree had
//! uncommitted changes), the input files' hashes, the command line, the date and the cores.
//! Written into `summary.json` by `run`, read back by `report`; the sweep's shard records use
//! the same hash and revision.

use std::process::{Command, Stdio};

use serde::{Deserialize, Serialize};

/// One input file and the FNV-1a hash of its bytes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FileHash {
    /// The path as given on the command line (or resolved, for an include).
    pub path: String,
    /// [`fnv1a_hex`] of its bytes.
    pub fnv1a: String,
}

/// How a result was made: the `provenance` object of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The crate version that made it.
    pub crate_version: String,
    /// `git rev-parse HEAD` of the checkout it ran in, or `unknown`.
    pub git_revision: String,
    /// Whether tracked files differed from that revision (None outside a git checkout).
    pub git_dirty: Option<bool>,
    /// The scenario file and its include, hashed.
    pub scenario_files: Vec<FileHash>,
    /// The command line, one argument per entry.
    pub command_line: Vec<String>,
    /// When it was made, UTC, RFC 3339 to the second.
    pub date_utc: String,
    /// The machine's cores (available parallelism).
    pub cores: usize,
    /// Worker threads the batch ran on.
    pub threads: usize,
}

impl Provenance {
    /// The provenance of this process now: `files` are (path, text) of the inputs, `threads`
    /// the workers it runs on.
    pub fn of_this_process<'a>(files: impl IntoIterator<Item = (String, &'a str)>, threads: usize) -> Self {
        Self {
            crate_version: env!("CARGO_PKG_VERSION").to_string(),
            git_revision: git_revision(),
            git_dirty: git_dirty(),
            scenario_files: files
                .into_iter()
                .map(|(path, text)| FileHash { path, fnv1a: fnv1a_hex(text.as_bytes()) })
                .collect(),
            command_line: std::env::args().collect(),
            date_utc: utc_now(),
            cores: cores(),
            threads,
        }
    }
}

/// FNV-1a 64-bit hash of bytes, as 16 hex digits.
pub fn fnv1a_hex(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

fn git(args: &[&str]) -> Option<String> {
    Command::new("git")
        .args(args)
        .stderr(Stdio::null())
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
}

/// The source revision: `git rev-parse HEAD`, or `unknown` outside a git checkout.
pub fn git_revision() -> String {
    git(&["rev-parse", "HEAD"])
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown".to_string())
}

/// Whether tracked files differ from HEAD (untracked files, such as results, do not count);
/// None outside a git checkout.
pub fn git_dirty() -> Option<bool> {
    git(&["status", "--porcelain", "--untracked-files=no"]).map(|s| !s.trim().is_empty())
}

/// The machine's cores as the standard library sees them (1 if unknown).
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Now, UTC, as `YYYY-MM-DDThh:mm:ssZ`.
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    rfc3339_utc(secs)
}

/// Seconds since the Unix epoch as `YYYY-MM-DDThh:mm:ssZ` (proleptic Gregorian calendar,
/// H. Hinnant's days-to-civil algorithm).
pub fn rfc3339_utc(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1_460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z", rem / 3_600, rem % 3_600 / 60, rem % 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_match_known_instants() {
        assert_eq!(rfc3339_utc(0), "1970-01-01T00:00:00Z");
        assert_eq!(rfc3339_utc(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(rfc3339_utc(1_709_210_096), "2024-02-29T12:34:56Z");
        assert_eq!(rfc3339_utc(4_102_444_799), "2099-12-31T23:59:59Z");
    }

    #[test]
    fn fnv1a_matches_the_reference_values() {
        assert_eq!(fnv1a_hex(b""), "cbf29ce484222325");
        assert_eq!(fnv1a_hex(b"a"), "af63dc4c8601ec8c");
    }

    #[test]
    fn provenance_round_trips_through_json() {
        let p = Provenance::of_this_process([("s.toml".to_string(), "x = 1")], 2);
        assert_eq!(p.scenario_files[0].fnv1a, fnv1a_hex(b"x = 1"));
        assert_eq!(p.threads, 2);
        let back: Provenance = serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
        assert_eq!(back, p);
    }
}
