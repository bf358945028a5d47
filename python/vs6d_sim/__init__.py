"""vs6d-sim from Python: the simulator's batch runs, sweeps and recordings as numpy arrays and
pandas DataFrames, and visual-servoing laws written in Python run by the Rust loop.

    import vs6d_sim
    r = vs6d_sim.run("test1_large_motion")      # a packaged scenario, or a path to a file
    r.summary["claims"][0]["reproduced"]        # summary.json, as dicts
    r.runs[0].q                                 # (n, 6) joint angles, rad
    r.to_pandas()[0]                            # one tidy DataFrame per run
    vs6d_sim.scenarios(), vs6d_sim.sweeps()     # the packaged names

Every function releases the GIL while Rust runs; Ctrl-C stops a batch soon after (before the
next run, or within 0.5 s of simulated time) and raises KeyboardInterrupt, leaving in `out`
only complete recordings and no summary, as SIGINT does for the CLI.
"""

from ._native import LawUnavailable, ScenarioError, Vs6dError, __version__, registered_laws
from .api import check, read_recording, run, sweep
from .law import Law
from .packaged import data_dir, scenario_path, scenarios, sweep_path, sweeps
from .result import Result, Run

__all__ = [
    "Law",
    "LawUnavailable",
    "Result",
    "Run",
    "ScenarioError",
    "Vs6dError",
    "__version__",
    "check",
    "data_dir",
    "read_recording",
    "registered_laws",
    "run",
    "scenario_path",
    "scenarios",
    "sweep",
    "sweep_path",
    "sweeps",
]
