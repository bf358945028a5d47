"""scenarios/ur5_eye_to_hand.toml (issue 33): the UR5 from its URDF alone, every law at the
torque level through a 0.41 m, 66° motion.

The URDF comes from scripts/robots.sh (PyPI's example-robot-data) in $VS6D_ROBOTS (default
target/robots, the path the scenario names). python/ci.sh sets VS6D_REQUIRE_PINOCCHIO=1, so
that there a missing URDF fails instead of skipping.
"""

import json
import os
import pathlib
import subprocess

import pytest

from conftest import REPO, cli_binary

REQUIRED = os.environ.get("VS6D_REQUIRE_PINOCCHIO") == "1"
CACHE = pathlib.Path(os.environ.get("VS6D_ROBOTS", REPO / "target" / "robots"))
SCENARIO = REPO / "scenarios" / "ur5_eye_to_hand.toml"
LAWS = ["6dvs", "ibvs", "pbvs", "2.5dvs", "g6dvs"]


def missing(why):
    if REQUIRED:
        pytest.fail(why)
    pytest.skip(why)


@pytest.fixture
def scenario(tmp_path):
    """The shipped file, its URDF path pointed at the cache wherever $VS6D_ROBOTS puts it."""
    urdf = CACHE / "ur5_robot.urdf"
    if not urdf.exists():
        missing(f"{urdf}: missing; run scripts/robots.sh VENV")
    text = SCENARIO.read_text().replace('urdf = "../target/robots/ur5_robot.urdf"', f'urdf = "{urdf}"')
    assert f'urdf = "{urdf}"' in text
    path = tmp_path / "ur5_eye_to_hand.toml"
    path.write_text(text)
    return path


def cli():
    path = cli_binary()
    if path is None:
        missing("no vs6d-sim binary: cargo build --release")
    return path


def test_endpoints_are_numerical_ik_solutions_away_from_the_wrist_singularity(scenario):
    out = subprocess.run([cli(), "check", str(scenario), "--json"], capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
    check = json.loads(out.stdout)
    initial, desired = check["endpoints"][:2]
    # Both ends in the elbow-up branch of the reference posture, q5 far from 0.
    for ep in (initial, desired):
        assert 0.5 < ep["q"][4] < 2.0, ep["q"]
        assert ep["min_border_margin_px"] > 100.0
    moved = [abs(a - b) for a, b in zip(initial["q"], desired["q"])]
    assert max(moved) < 1.5, f"no branch change between the endpoints: {moved}"


def test_every_law_converges_on_the_ur5(scenario, tmp_path, capsys):
    out_dir = tmp_path / "out"
    out = subprocess.run(
        [cli(), "run", str(scenario), "--out", str(out_dir), "--no-mcap"], capture_output=True, text=True, check=False
    )
    assert out.returncode == 0, out.stderr
    summary = json.loads((out_dir / "summary.json").read_text())
    runs = {r["law"]: r for r in summary["runs"]}
    assert sorted(runs) == sorted(LAWS)
    with capsys.disabled():
        for law in LAWS:
            r = runs[law]
            print(
                f"ur5_eye_to_hand {law}: {r['status']}, t_conv {r['convergence_time_s']:.2f} s, "
                f"final {r['final_position_error_mm']:.2f} mm / {r['final_orientation_error_deg']:.2f} deg, "
                f"path {r['path_length_m']:.3f} m (line {r['straight_line_m']:.3f}), peak q̇ {max(r['peak_joint_speed_rad_s']):.3f} rad/s"
            )
    for law in LAWS:
        assert runs[law]["status"] == "converged", runs[law]
        assert runs[law]["final_position_error_mm"] < 1.0
    assert summary["claims"] and all(c["reproduced"] is True for c in summary["claims"]), summary["claims"]
