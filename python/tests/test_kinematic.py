"""A kinematic scenario (issue 32) from Python: ViSP's tutorial-ibvs-4pts as a file and as a
dict, its runs' ``marker_in_camera`` and ``camera_twist`` row by row against ViSP's own
program (tests/visp/oracle.cpp, built by scripts/visp/build.sh) when it is built."""

import os
import subprocess
import tomllib
from pathlib import Path

import numpy as np
import pytest
import vs6d_sim
from conftest import REPO

SCENARIO = REPO / "scenarios" / "visp_ibvs_4pts.toml"


def oracle() -> Path:
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    binary = target / "visp" / "visp_oracle"
    if not binary.is_file():
        if os.environ.get("CI"):
            pytest.fail(f"{binary} is missing: run scripts/visp/install.sh && scripts/visp/build.sh")
        pytest.skip(f"{binary} is not built (scripts/visp/build.sh)")
    return binary


def visp_rows(interaction: str, iterations: int) -> np.ndarray:
    command = [str(oracle()), "ibvs4pts", "--interaction", interaction, "--iters", str(iterations)]
    out = subprocess.run(command, capture_output=True, text=True, check=True)
    lines = [line for line in out.stdout.splitlines() if not line.startswith("#")][1:]
    return np.array([[float(x) for x in line.split(",")] for line in lines])


def test_a_kinematic_run_has_the_marker_in_the_camera_and_the_camera_twist() -> None:
    result = vs6d_sim.run(SCENARIO, jobs=1)
    assert result.summary["plant"] == "kinematic"
    assert {r["status"] for r in result.summary["runs"]} == {"converged"}
    ibvs = result.run("ibvs")
    # 20 s of 0.04 s law periods: one row per law tick.
    assert ibvs.marker_in_camera.shape == (500, 7) and ibvs.camera_twist.shape == (500, 6)
    assert not hasattr(ibvs, "q"), "a kinematic run has no joints"
    assert list(ibvs.arrays) == [k for k in vs6d_sim.result.ARRAYS if k not in vs6d_sim.result.ARM_ONLY]
    # The first row is the scenario's initial cMo.
    np.testing.assert_allclose(ibvs.marker_in_camera[0, :3], [0.15, -0.1, 1.0], atol=1e-15)
    frame = ibvs.to_pandas()
    assert list(frame.columns[:5]) == ["law", "variant", "t", "marker_x", "marker_y"]


@pytest.mark.parametrize("interaction", ["current", "desired", "mean"])
def test_marker_in_camera_and_camera_twist_agree_with_visp(interaction: str) -> None:
    result = vs6d_sim.run(SCENARIO, laws=["ibvs"], jobs=1)
    run = result.run("ibvs", "nominal" if interaction == "current" else interaction)
    rows = visp_rows(interaction, len(run.t))
    assert rows.shape[0] == len(run.t)
    assert np.abs(run.camera_twist - rows[:, 1:7]).max() <= 1e-9
    assert np.abs(run.marker_in_camera[:, :3] - rows[:, 8:11]).max() <= 1e-9


def test_check_and_the_packaged_name() -> None:
    checked = vs6d_sim.check(SCENARIO)
    assert checked["plant"] == "kinematic" and checked["rig"] == "mono"
    assert checked["runs"] == ["ibvs", "ibvs-desired", "ibvs-mean", "pbvs"]
    assert "visp_ibvs_4pts" in vs6d_sim.scenarios()


def test_the_scenario_runs_given_as_a_dict() -> None:
    table = tomllib.loads(SCENARIO.read_text())
    table["laws"] = ["pbvs"]
    result = vs6d_sim.run(table, base=SCENARIO)
    assert [r["law"] for r in result.summary["runs"]] == ["pbvs"]
    assert result.run("pbvs").camera_twist.shape == (500, 6)
