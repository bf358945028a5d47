//! The sweep's IK-branch labels (issue 35): a pair's `branch_change` says the goal has no
//! configuration in the start's IK branch inside the joint limits, checked here against the
//! arm's own IK solutions of both poses; `same_branch_only` draws only same-branch pairs
//! without moving any pair that was one already; and `merge` reports the two sides apart.

mod common;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use vs6d_sim::robot::{frame_pose, link_poses, solve_all, IkBranch, JointVector, RobotModel};
use vs6d_sim::sweep::{load_sweep, CsvRow, Prepared};

const SAMPLES: usize = 108;

/// The branches of the solutions of `model`'s marker at `q`'s pose that are `margin` inside
/// every limit, and the branch of `q` itself among them.
fn branches_at(model: &RobotModel, q: &JointVector, margin: f64) -> (BTreeSet<IkBranch>, Option<IkBranch>) {
    let frame = model.frame("marker").unwrap();
    let pose = frame_pose(&link_poses(model, q), frame);
    let all = solve_all(model, frame, &pose).unwrap();
    let inside = |s: &JointVector| {
        model.joints.iter().enumerate().all(|(k, j)| s[k] > j.lower + margin && s[k] < j.upper - margin)
    };
    let own = all.iter().find(|s| (s.q - q).norm() < 1e-6).map(|s| s.branch);
    (all.iter().filter(|s| inside(&s.q)).map(|s| s.branch).collect(), own)
}

fn with_same_branch_only(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string("scenarios/sweeps/rotation_group.toml").unwrap();
    let base = std::fs::canonicalize("scenarios/test1_large_motion.toml").unwrap();
    let text = text.replace(
        "base = \"../test1_large_motion.toml\"",
        &format!("base = {:?}", base.display().to_string()),
    ) + "same_branch_only = true\n";
    let file = dir.join("rotation_group_same_branch.toml");
    std::fs::write(&file, text).unwrap();
    file
}

#[test]
fn branch_change_is_the_goal_having_no_configuration_in_the_starts_branch() {
    let sweep = load_sweep(Path::new("scenarios/sweeps/rotation_group.toml")).unwrap();
    let model = RobotModel::from_urdf_file(&sweep.base.urdf_path).unwrap();
    let margin = sweep.spec.poses.joint_margin_rad;
    let prepared = Prepared::new(sweep).unwrap();
    let mut changes = 0;
    for i in 0..SAMPLES {
        let s = prepared.sample(i).unwrap();
        let (_, start_own) = branches_at(&model, &s.start.1, margin);
        let (goal_inside, goal_own) = branches_at(&model, &s.goal.1, 0.0);
        let (goal_with_margin, _) = branches_at(&model, &s.goal.1, margin);
        assert!(!goal_with_margin.is_empty(), "sample {i}: the goal is reachable with the sampler's margin");
        assert_eq!(start_own, Some(s.start_branch), "sample {i}: the start configuration's own branch");
        assert_eq!(goal_own, Some(s.goal_branch), "sample {i}: the goal configuration's own branch");
        assert_eq!(
            s.branch_change(),
            !goal_inside.contains(&s.start_branch),
            "sample {i}: start {} goal {} (the goal's branches inside the limits: {goal_inside:?})",
            s.start_branch,
            s.goal_branch
        );
        changes += usize::from(s.branch_change());
    }
    // Both sides occur in the rotation group's first samples (about a quarter change).
    assert!(changes > SAMPLES / 10 && changes < SAMPLES / 2, "{changes} of {SAMPLES} need a branch change");
}

#[test]
fn same_branch_only_redraws_only_the_pairs_that_needed_a_change() {
    let tmp = tempfile::tempdir().unwrap();
    let all = Prepared::new(load_sweep(Path::new("scenarios/sweeps/rotation_group.toml")).unwrap()).unwrap();
    let same = Prepared::new(load_sweep(&with_same_branch_only(tmp.path())).unwrap()).unwrap();
    let mut redrawn = 0;
    for i in 0..SAMPLES {
        let (a, b) = (all.sample(i).unwrap(), same.sample(i).unwrap());
        assert!(!b.branch_change(), "sample {i}: {} → {}", b.start_branch, b.goal_branch);
        assert_eq!((a.index, a.axis_class), (b.index, b.axis_class), "sample {i} keeps its stratum");
        if a.branch_change() {
            redrawn += 1;
            assert_ne!(a.goal.0, b.goal.0, "sample {i} needed a change and is redrawn");
        } else {
            assert_eq!(a, b, "sample {i} was a same-branch pair already: the same draw");
        }
    }
    assert!(redrawn > 0);
}

#[test]
fn merge_reports_same_branch_and_branch_change_runs_apart() {
    // The rotation group's first 24 samples, 50 ms each: both sides occur (checked below).
    let tmp = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("scenarios/sweeps/rotation_group.toml").unwrap();
    let base = std::fs::canonicalize("scenarios/test1_large_motion.toml").unwrap();
    let text = text
        .replace("base = \"../test1_large_motion.toml\"", &format!("base = {:?}", base.display().to_string()))
        .replace("duration_s = 40.0", "duration_s = 0.05\nlaws = [\"pbvs\", \"6dvs\"]");
    let file = tmp.path().join("rg.toml");
    std::fs::write(&file, text).unwrap();
    let out = tmp.path().join("out");
    let run =
        common::vs6d(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--samples", "24"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let merge = common::vs6d(&["merge", out.to_str().unwrap()]);
    assert!(merge.status.success(), "{}", String::from_utf8_lossy(&merge.stderr));

    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert_eq!(&header[header.len() - 3..], ["start_branch", "goal_branch", "branch_change"]);
    let rows: Vec<CsvRow> = csv.lines().skip(1).map(|l| CsvRow::parse(l).unwrap()).collect();
    let mut changed = BTreeSet::new();
    for r in &rows {
        let change = r.get("branch_change") == "true";
        assert_eq!(change, r.get("start_branch") != r.get("goal_branch"), "{r:?}");
        if change {
            changed.insert(r.get("sample"));
        }
    }
    let prepared = Prepared::new(load_sweep(&file).unwrap()).unwrap();
    let expected: BTreeSet<String> =
        (0..24).filter(|&i| prepared.sample(i).unwrap().branch_change()).map(|i| i.to_string()).collect();
    let changed: BTreeSet<String> = changed.into_iter().map(str::to_string).collect();
    assert_eq!(changed, expected, "the CSV's label is the sampler's");
    assert!(!changed.is_empty() && changed.len() < 24, "both sides in samples 0–23: {changed:?}");

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep_summary.json")).unwrap()).unwrap();
    for law in ["pbvs", "6dvs"] {
        let l = &summary["laws"][law];
        let runs = |side: &str| l[side]["runs"].as_u64().unwrap();
        assert_eq!(runs("same_branch") + runs("branch_change"), l["runs"].as_u64().unwrap(), "{l}");
        assert_eq!(runs("branch_change"), changed.len() as u64, "{law}: one run per changed sample");
        let converged = |side: &str| l[side]["converged"].as_u64().unwrap();
        assert_eq!(converged("same_branch") + converged("branch_change"), l["converged"].as_u64().unwrap());
    }
    let coverage = &summary["coverage"]["branch_change_pairs"];
    let counted: u64 = ["marker_normal", "optical_axis", "other"]
        .iter()
        .flat_map(|c| coverage[c].as_array().unwrap().iter().map(|v| v.as_u64().unwrap()))
        .sum();
    assert_eq!(counted, changed.len() as u64);
    for f in ["success_vs_rotation_same_branch.png", "success_vs_rotation_branch_change.png"] {
        assert!(std::fs::read(out.join("figures").join(f)).unwrap().starts_with(b"\x89PNG"), "{f}");
    }
}
