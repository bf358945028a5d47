"""Errors are Python exceptions carrying the CLI's one-line message."""

import subprocess

import pytest

import vs6d_sim
from conftest import REPO, TEST1, cli_binary


def bad_scenario(tmp_path):
    text = (REPO / TEST1).read_text().replace("duration_s = 40.0", "duration_s = -1.0")
    path = tmp_path / "bad.toml"
    path.write_text(text.replace('include = "common.toml"', f'include = "{REPO}/scenarios/common.toml"'))
    return path


def test_scenario_error_names_file_line_and_field(tmp_path):
    path = bad_scenario(tmp_path)
    with pytest.raises(vs6d_sim.ScenarioError) as e:
        vs6d_sim.check(path)
    message = str(e.value)
    assert message.startswith(f"{path}:4: duration_s: "), message
    binary = cli_binary()
    if binary is None:
        pytest.skip("the CLI is not built here")
    cli = subprocess.run([binary, "check", str(path)], capture_output=True, text=True)
    assert cli.returncode != 0
    assert cli.stderr.strip() == f"error: {message}"


def test_toml_text_errors_name_the_file_it_stands_for():
    with pytest.raises(vs6d_sim.ScenarioError, match=r"mine\.toml:\d+: "):
        vs6d_sim.run("laws = [\n", base="mine.toml")
    with pytest.raises(vs6d_sim.ScenarioError, match=r"scenario\.toml:\d+: laws"):
        vs6d_sim.check(
            (REPO / TEST1).read_text().replace('"pbvs"', '"nope"').replace(
                '"common.toml"', '"scenarios/common.toml"'
            )
        )


def test_missing_file_and_bad_arguments():
    with pytest.raises(vs6d_sim.Vs6dError, match="nowhere.toml: cannot read"):
        vs6d_sim.run("scenarios/nowhere.toml")
    with pytest.raises(ValueError, match=r'laws: unknown law "nope"; known: 6dvs, ibvs'):
        vs6d_sim.run(TEST1, laws=["nope"])
    with pytest.raises(ValueError, match="laws: law \"pbvs\" is listed twice"):
        vs6d_sim.run(TEST1, laws=["pbvs", "pbvs"])
    with pytest.raises(ValueError, match="jobs: needs at least one worker thread"):
        vs6d_sim.run(TEST1, laws=["pbvs"], jobs=0)
    with pytest.raises(ValueError, match="shard"):
        vs6d_sim.sweep("scenarios/sweeps/smoke.toml", shard="3/2")
    with pytest.raises(TypeError, match="scenario: expected a path"):
        vs6d_sim.run(42)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="scenario dict"):
        vs6d_sim.check({"duration_s": None})
    with pytest.raises(vs6d_sim.Vs6dError, match="no summary section|cannot read"):
        vs6d_sim.read_recording(REPO / TEST1)


class Broken(vs6d_sim.Law):
    dim = 6

    def features(self, ctx, obs):
        return obs[0, :3].reshape(6)

    def j_img(self, ctx, obs):
        raise ZeroDivisionError("my law's own bug")


def test_a_python_law_exception_is_raised_from_run():
    with pytest.raises(ZeroDivisionError, match="my law's own bug"):
        vs6d_sim.run(TEST1, laws=["broken"], extra_laws={"broken": Broken()}, jobs=1)


def test_extra_law_names_and_shapes_are_checked():
    with pytest.raises(vs6d_sim.Vs6dError, match='extra_laws: ibvs: "ibvs" is a registered law'):
        vs6d_sim.run(TEST1, extra_laws={"ibvs": Broken()})

    class NoDim(vs6d_sim.Law):
        pass

    with pytest.raises(TypeError, match="dim must be a positive int"):
        vs6d_sim.run(TEST1, extra_laws={"nodim": NoDim()})

    class WrongShape(Broken):
        def j_img(self, ctx, obs):
            import numpy as np

            return np.zeros((6, 5))

    with pytest.raises(ValueError, match=r"J_img is \[6, 5\], expected \[6, 6\]"):
        vs6d_sim.run(TEST1, laws=["wrong"], extra_laws={"wrong": WrongShape()}, jobs=1)
