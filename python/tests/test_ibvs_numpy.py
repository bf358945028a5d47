"""The numpy IBVS of examples/ibvs_numpy.py servoes Test 1 as the built-in IBVS does."""

import importlib.util

from conftest import REPO, TEST1


def load_example():
    spec = importlib.util.spec_from_file_location("ibvs_numpy", REPO / "python/examples/ibvs_numpy.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_numpy_ibvs_matches_the_builtin_within_1e6_rad(capsys):
    diff = load_example().main(TEST1)
    assert diff <= 1e-6, diff
    assert "largest |q_numpy − q_rust|" in capsys.readouterr().out


def test_the_comparison_can_fail():
    """A numpy IBVS with its J_img's sign flipped does not servo like the built-in one."""
    example = load_example()

    class Flipped(example.IbvsNumpy):  # type: ignore[name-defined]
        def j_img(self, ctx, obs):
            return -super().j_img(ctx, obs)

    import numpy as np

    import vs6d_sim

    r = vs6d_sim.run(TEST1, laws=["ibvs", "flipped"], extra_laws={"flipped": Flipped()})
    assert np.max(np.abs(r.run("ibvs").q[: len(r.run("flipped").q)] - r.run("flipped").q)) > 1e-3
    assert r.summary["runs"][1]["status"] != "converged"
