"""The installed package: one version with the crate, and the packaged scenarios, sweeps and
URDF, run by bare name from a directory outside the checkout."""

import filecmp
import importlib.metadata
import pathlib
import tomllib

import pytest

import vs6d_sim
from conftest import REPO, TEST1


def without_provenance(summary):
    return {k: v for k, v in summary.items() if k != "provenance"}


def package_version(manifest):
    with open(manifest, "rb") as f:
        return tomllib.load(f)["package"]["version"]


def imported_from_checkout():
    return pathlib.Path(vs6d_sim.__file__).resolve().is_relative_to(REPO)


def test_version_is_the_crate_version():
    assert vs6d_sim.__version__ == package_version(REPO / "Cargo.toml")
    assert vs6d_sim.__version__ == package_version(REPO / "python" / "Cargo.toml")
    assert vs6d_sim.__version__ == importlib.metadata.version("vs6d-sim")


def test_packaged_data_is_the_checkouts(monkeypatch, tmp_path):
    if imported_from_checkout():
        pytest.skip("vs6d_sim is imported from the checkout, which has no packaged copy")
    monkeypatch.chdir(tmp_path)
    data = vs6d_sim.data_dir()
    assert data == pathlib.Path(vs6d_sim.__file__).resolve().parent / "data"
    for folder in ["scenarios", "urdf"]:
        checkout = sorted(p.relative_to(REPO) for p in (REPO / folder).rglob("*") if p.is_file())
        packaged = sorted(p.relative_to(data) for p in (data / folder).rglob("*") if p.is_file())
        assert packaged == checkout, "reinstall the package: pip install ./python"
        _, mismatch, errors = filecmp.cmpfiles(REPO, data, [str(p) for p in checkout], shallow=False)
        assert mismatch == errors == [], "reinstall the package: pip install ./python"


def test_bare_name_runs_the_packaged_scenario_outside_the_checkout(monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    assert not pathlib.Path.cwd().resolve().is_relative_to(REPO)
    r = vs6d_sim.run("test1_large_motion", laws=["6dvs"], jobs=1)
    assert r.summary["scenario"] == "test1_large_motion"
    assert [(x["law"], x["status"]) for x in r.summary["runs"]] == [("6dvs", "converged")]
    claims = {c["text"]: c["reproduced"] for c in r.summary["claims"] if c["law"] == "6dvs"}
    assert claims and all(v is True for v in claims.values()), claims
    # Summaries record the simulator crate's version: the package's is the same.
    assert r.summary["provenance"]["crate_version"] == vs6d_sim.__version__
    # The packaged copy runs as the checkout's file does (with ".toml" too).
    monkeypatch.chdir(REPO)
    same = vs6d_sim.run(TEST1, laws=["6dvs"], jobs=1)
    assert without_provenance(same.summary) == without_provenance(r.summary)
    assert (same.run("6dvs").q == r.run("6dvs").q).all()
    monkeypatch.chdir(tmp_path)
    assert vs6d_sim.check("test1_large_motion.toml")["endpoints"] == vs6d_sim.check(REPO / TEST1)["endpoints"]


def test_packaged_names_and_paths():
    names = vs6d_sim.scenarios()
    assert "test1_large_motion" in names and "common" not in names
    assert names == sorted(p.stem for p in (REPO / "scenarios").glob("*.toml") if p.stem != "common")
    assert vs6d_sim.scenario_path("test1_large_motion").read_text() == (REPO / TEST1).read_text()
    assert vs6d_sim.sweeps() == sorted(p.stem for p in (REPO / "scenarios" / "sweeps").glob("*.toml"))
    assert vs6d_sim.sweep_path("smoke.toml").name == "smoke.toml"
    assert (vs6d_sim.data_dir() / "urdf" / "tx90.urdf").is_file()


def test_unknown_name_lists_the_packaged_ones(monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError, match=r"scenario 'test1_large_moton': .*packaged: .*test1_large_motion"):
        vs6d_sim.run("test1_large_moton")
    with pytest.raises(ValueError, match=r"sweep 'smok': .*packaged: .*smoke"):
        vs6d_sim.sweep("smok")
    # A path is not a name: it is read as today, and its error names the file.
    with pytest.raises(vs6d_sim.Vs6dError, match=r"nowhere/test1_large_motion\.toml: cannot read"):
        vs6d_sim.check("nowhere/test1_large_motion.toml")


def test_a_file_here_wins_over_the_packaged_name(monkeypatch, tmp_path):
    text = (REPO / TEST1).read_text().replace("duration_s = 40.0", "duration_s = 12.5")
    text = text.replace('include = "common.toml"', f'include = "{REPO}/scenarios/common.toml"')
    (tmp_path / "test1_large_motion.toml").write_text(text)
    monkeypatch.chdir(tmp_path)
    assert vs6d_sim.check("test1_large_motion.toml")["resolved"]["duration_s"] == 12.5
    assert vs6d_sim.check("test1_large_motion")["resolved"]["duration_s"] == 40.0


def test_bare_sweep_name_runs_outside_the_checkout(monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    df = vs6d_sim.sweep("smoke", samples=1, jobs=2)
    assert set(df["law"]) == set(vs6d_sim.check("test1_large_motion")["resolved"]["laws"])
    assert (df["sample"] == 0).all()
