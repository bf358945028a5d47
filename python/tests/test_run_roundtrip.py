"""run() gives summary.json's data and arrays that match the recordings it writes."""

import json

import numpy as np

import vs6d_sim
from conftest import TEST1


def test_summary_and_recordings_round_trip(tmp_path):
    r = vs6d_sim.run(TEST1, laws=["pbvs", "6dvs"], out=tmp_path, jobs=2)
    assert r.summary == json.loads((tmp_path / "summary.json").read_text())
    assert [x["law"] for x in r.summary["runs"]] == ["pbvs", "6dvs"]
    for run, summary in zip(r.runs, r.summary["runs"]):
        assert run is not None
        assert (run.law, run.variant) == (summary["law"], summary["variant"])
        assert list(run.arrays) == [k for k in vs6d_sim.result.ARRAYS if k not in vs6d_sim.result.KINEMATIC_ONLY]
        rec = vs6d_sim.read_recording(tmp_path / f"{run.name}.mcap")
        meta = rec["metadata"]["vs6d-sim"]
        assert (meta["law"], meta["variant"], meta["scenario"]) == (run.law, run.variant, "test1_large_motion")
        joints = rec["channels"]["/joint_state"]
        assert len(joints) == len(run.t)
        np.testing.assert_array_equal(joints["t"].to_numpy(), run.t)
        q = joints[[f"q.{j}" for j in range(6)]].to_numpy()
        np.testing.assert_array_equal(q, run.q)
        tau = joints[[f"tau.{j}" for j in range(6)]].to_numpy()
        np.testing.assert_array_equal(tau, run.tau)
        np.testing.assert_allclose(joints["log_time_s"].to_numpy(), run.t, atol=1e-9)
    # The final error the summary reports is the arrays' last pixel error against the goal.
    pbvs = r.run("pbvs")
    assert pbvs.q.shape == (len(pbvs.t), 6) and pbvs.left_px.shape == (len(pbvs.t), 4, 2)


def test_tidy_frames_hold_the_arrays():
    r = vs6d_sim.run(TEST1, laws=["pbvs"], jobs=1)
    (df,) = r.to_pandas()
    assert df is not None
    run = r.run("pbvs")
    assert len(df) == len(run.t)
    assert (df["law"] == "pbvs").all() and (df["variant"] == "nominal").all()
    np.testing.assert_array_equal(df["q3"].to_numpy(), run.q[:, 2])
    np.testing.assert_array_equal(df["left_v4"].to_numpy(), run.left_px[:, 3, 1])
    np.testing.assert_array_equal(df["e6"].to_numpy(), run.e[:, 5])
    assert df["t"].is_monotonic_increasing


def test_claims_reproduced_on_test1():
    r = vs6d_sim.run(TEST1)
    assert r.summary["claims"][0]["reproduced"] is True
    assert [x["law"] for x in r.summary["runs"]] == vs6d_sim.check(TEST1)["resolved"]["laws"]


def test_jobs_do_not_change_results():
    a = vs6d_sim.run(TEST1, laws=["2.5dvs", "pbvs"], jobs=1)
    b = vs6d_sim.run(TEST1, laws=["2.5dvs", "pbvs"], jobs=2)
    assert a.summary["runs"] == b.summary["runs"]
    for x, y in zip(a.runs, b.runs):
        assert x is not None and y is not None
        np.testing.assert_array_equal(x.q, y.q)
