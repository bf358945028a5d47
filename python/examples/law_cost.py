"""What a law written in Python costs: Test 1's IBVS run alone on one thread, built in and as
examples/ibvs_numpy.py, timed over `repeats` runs each (best of), with the time spent inside
the Python law's own code measured apart from the crossing into Python and back.

    python python/examples/law_cost.py [repeats]
"""

import sys
import time

import vs6d_sim
from ibvs_numpy import IbvsNumpy

TEST1 = "scenarios/test1_large_motion.toml"
CALLS = []  # (seconds inside evaluate) per law update, across deep copies


class Timed(IbvsNumpy):
    def evaluate(self, ctx, obs):
        start = time.perf_counter()
        out = super().evaluate(ctx, obs)
        CALLS.append(time.perf_counter() - start)
        return out


def best_of(repeats, **kw):
    times = []
    for _ in range(repeats):
        CALLS.clear()
        start = time.perf_counter()
        vs6d_sim.run(TEST1, jobs=1, **kw)
        times.append(time.perf_counter() - start)
    return min(times)


def main(repeats=3):
    rust = best_of(repeats, laws=["ibvs"])
    py = best_of(repeats, laws=["ibvs_numpy"], extra_laws={"ibvs_numpy": Timed()})
    n, inside = len(CALLS), sum(CALLS)
    extra = py - rust
    print(f"Test 1, IBVS, one thread, best of {repeats}: built-in {rust:.2f} s, numpy law {py:.2f} s")
    print(f"{n} law updates per run: +{extra:.2f} s per run, +{1e6 * extra / n:.0f} µs per update")
    print(f"  of which the law's numpy code {1e6 * inside / n:.0f} µs, "
          f"the crossing into Python and back, net of the built-in law it replaces, {1e6 * (extra - inside) / n:.0f} µs")


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:]))
