"""A scenario given as a dict or TOML text runs as its file does; check() plans it."""

import tomllib

import vs6d_sim
from conftest import REPO, TEST1


def without_provenance(summary):
    return {k: v for k, v in summary.items() if k != "provenance"}


def test_dict_scenario_equals_its_file():
    with open(REPO / TEST1, "rb") as f:
        table = tomllib.load(f)
    from_file = vs6d_sim.run(TEST1, laws=["pbvs"], jobs=1)
    from_dict = vs6d_sim.run(table, laws=["pbvs"], jobs=1, base=TEST1)
    assert without_provenance(from_dict.summary) == without_provenance(from_file.summary)
    assert (from_dict.run("pbvs").q == from_file.run("pbvs").q).all()


def test_toml_text_equals_its_file():
    text = (REPO / TEST1).read_text()
    assert vs6d_sim.check(text, base=TEST1)["endpoints"] == vs6d_sim.check(TEST1)["endpoints"]


def test_check_lists_the_planned_runs():
    c = vs6d_sim.check("scenarios/test2_calibration_error.toml")
    assert c["scenario"] == "test2_calibration_error"
    assert len(c["runs"]) == len(set(c["runs"])) > len(c["resolved"]["laws"])
    assert {e["name"] for e in c["endpoints"]} >= {"initial", "desired"}
