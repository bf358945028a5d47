"""What a law written in Python costs: Test 1's IBVS run alone on one thread, built in and as
a Python law, timed over `repeats` runs each (best of), with the time spent inside the Python
law's own code measured apart from the crossing into Python and back. Twice: the numpy IBVS of
examples/ibvs_numpy.py (current interaction matrix, stereo triangulation in Python) against
the built-in one, and a Python IBVS with the desired interaction matrix L* (computed once at
the goal, so each update is a subtraction) against the built-in `desired` variant, which
isolates the crossing.

    python python/examples/law_cost.py [repeats]
"""

import sys
import time
import tomllib

import vs6d_sim
from ibvs_numpy import IbvsNumpy

TEST1 = "scenarios/test1_large_motion.toml"
CALLS: list[float] = []  # (seconds inside evaluate) per law update, across deep copies


class Timed(IbvsNumpy):
    def evaluate(self, ctx, obs):
        start = time.perf_counter()
        out = super().evaluate(ctx, obs)
        CALLS.append(time.perf_counter() - start)
        return out


class TimedDesired(Timed):
    """IBVS with L*: J_img fixed at the goal."""

    def set_goal(self, ctx, desired):
        super().set_goal(ctx, desired)
        self.l_star = IbvsNumpy.j_img(self, ctx, desired)

    def j_img(self, ctx, obs):
        return self.l_star


def best_of(repeats, scenario=TEST1, **kw):
    times = []
    for _ in range(repeats):
        CALLS.clear()
        start = time.perf_counter()
        vs6d_sim.run(scenario, jobs=1, base=TEST1, **kw)
        times.append(time.perf_counter() - start)
    return min(times)


def compare(what, repeats, law, scenario=TEST1):
    rust = best_of(repeats, scenario, laws=["ibvs"])
    py = best_of(repeats, scenario, laws=["py"], extra_laws={"py": law})
    n, inside = len(CALLS), sum(CALLS)
    extra = py - rust
    print(f"{what}: built-in {rust:.2f} s, Python law {py:.2f} s per run;"
          f" {n} law updates: +{extra:.2f} s per run, +{1e6 * extra / n:.0f} µs per update,"
          f" of which the law's own numpy code {1e6 * inside / n:.0f} µs and the crossing"
          f" (GIL, arrays in and out, net of the built-in law's own cost) {1e6 * (extra - inside) / n:.0f} µs")


def main(repeats=3):
    print(f"Test 1, IBVS alone on one thread, best of {repeats}")
    compare("current L (examples/ibvs_numpy.py)", repeats, Timed())
    with open(TEST1, "rb") as f:
        desired = tomllib.load(f)
    desired.setdefault("law_settings", {})["ibvs_interaction"] = "desired"
    compare("desired L* (one subtraction per update)", repeats, TimedDesired(), desired)


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:]))
