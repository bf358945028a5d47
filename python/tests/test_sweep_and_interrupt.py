"""sweep() gives the CLI's CSV; Ctrl-C stops a batch as SIGINT stops the CLI."""

import signal
import subprocess
import sys
import time

import pandas as pd
import pytest

import vs6d_sim
from conftest import REPO, cli_binary

SMOKE = "scenarios/sweeps/smoke.toml"


def test_sweep_frame_is_the_cli_csv(tmp_path):
    df = vs6d_sim.sweep(SMOKE, samples=2, jobs=2)
    assert list(df.columns)[:6] == ["sample", "law", "variant", "seed", "translation_m", "rotation_deg"]
    assert sorted(set(df["sample"])) == [0, 1]
    assert set(df["law"]) == set(vs6d_sim.check("scenarios/test1_large_motion.toml")["resolved"]["laws"])
    shard = vs6d_sim.sweep(SMOKE, samples=2, shard="1/2", jobs=1)
    pd.testing.assert_frame_equal(shard.reset_index(drop=True), df[df["sample"] == 1].reset_index(drop=True))
    binary = cli_binary()
    if binary is None:
        pytest.skip("the CLI is not built here")
    subprocess.run([binary, "sweep", SMOKE, "--samples", "2", "--out", str(tmp_path)], check=True, capture_output=True)
    cli = pd.read_csv(tmp_path / "shard-0-of-1.csv")
    pd.testing.assert_frame_equal(df, cli)


CHILD = """
import sys, vs6d_sim
try:
    vs6d_sim.run("scenarios/test2_calibration_error.toml", jobs=1, out=sys.argv[1])
except KeyboardInterrupt:
    sys.exit(130)
sys.exit(0)
"""


def test_ctrl_c_stops_a_run_leaving_only_complete_recordings(tmp_path):
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(tmp_path)], cwd=REPO)
    deadline = time.time() + 120
    while not list(tmp_path.glob("*.mcap")) and time.time() < deadline and child.poll() is None:
        time.sleep(0.05)
    assert list(tmp_path.glob("*.mcap")), "no run finished within two minutes"
    sent = time.time()
    child.send_signal(signal.SIGINT)
    assert child.wait(timeout=60) == 130, "KeyboardInterrupt reaches the caller"
    stopped_s = time.time() - sent
    assert not (tmp_path / "summary.json").exists()
    done = sorted(tmp_path.glob("*.mcap"))
    planned = vs6d_sim.check("scenarios/test2_calibration_error.toml")["runs"]
    assert 0 < len(done) < len(planned), done
    assert not list(tmp_path.glob("*.partial"))
    for f in done:
        assert len(vs6d_sim.read_recording(f)["channels"]["/joint_state"]) > 0
    print(f"stopped {stopped_s:.2f} s after SIGINT")
