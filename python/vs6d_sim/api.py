"""The package's functions: run, check, sweep, read_recording."""

import io
import json
import os

import numpy as np
import pandas as pd

from . import _native
from .result import Result, Run
from .scenario_arg import scenario_arg


def run(scenario, laws=None, out=None, jobs=None, extra_laws=None, base=None):
    """Run every law × variant of a scenario, as ``vs6d-sim run`` does.

    scenario: a path, TOML text, or a dict (a parsed scenario file). Text and dicts stand for
    the file ``base`` (default ``./scenario.toml``): errors name it, its relative paths
    (``include``, the URDF) resolve against its folder and its stem is the default name.
    laws: the laws to run, in order (default: the scenario's list, then ``extra_laws``).
    out: a directory for ``summary.json`` and one MCAP per run (default: nothing written).
    jobs: worker threads (default: all cores); results are identical whatever the number.
    extra_laws: {name: vs6d_sim.Law instance}; each run servoes with its own deep copy.

    Returns a :class:`Result`. Raises ScenarioError (file:line: field: reason) for a bad
    scenario, ValueError for a bad argument, Vs6dError for other library errors, and any
    exception a Python law raised.
    """
    kind, value = scenario_arg(scenario)
    if extra_laws is not None and not isinstance(extra_laws, dict):
        raise TypeError("extra_laws: expected a dict {name: vs6d_sim.Law instance}")
    summary, arrays = _native.run(
        kind,
        value,
        None if base is None else os.fspath(base),
        None if laws is None else list(laws),
        None if out is None else os.fspath(out),
        jobs,
        extra_laws,
    )
    summary = json.loads(summary)
    runs = [None if a is None else Run(a) for a in arrays]
    return Result(summary, runs)


def check(scenario, base=None):
    """Validate, solve and plan a scenario without simulating (``vs6d-sim check --json``):
    a dict with its endpoints, run names and the resolved scenario. Raises as :func:`run`."""
    kind, value = scenario_arg(scenario)
    return json.loads(_native.check(kind, value, None if base is None else os.fspath(base)))


def sweep(file, samples=None, shard=None, jobs=None):
    """Run a sweep file's samples (``vs6d-sim sweep``): a DataFrame of the shard CSV's
    columns, one row per sample × law × variant. shard: (K, N) or "K/N" (default the whole
    sweep); samples overrides the file's count. ``df.attrs["undrawn"]`` lists the samples no
    draw could make."""
    if shard is None:
        shard = (0, 1)
    elif isinstance(shard, str):
        try:
            k, n = (int(x) for x in shard.split("/"))
        except ValueError:
            raise ValueError(f"shard {shard!r}: expected K/N with 0 ≤ K < N, e.g. 0/4") from None
        shard = (k, n)
    csv, undrawn = _native.sweep(os.fspath(file), samples, tuple(shard), jobs)
    df = pd.read_csv(io.StringIO(csv))
    df.attrs["undrawn"] = list(undrawn)
    return df


def _flatten(message, prefix=""):
    """A JSON message as flat columns: nested objects joined by '.', lists by index."""
    out = {}
    if isinstance(message, dict):
        for k, v in message.items():
            out.update(_flatten(v, f"{prefix}{k}."))
    elif isinstance(message, list):
        for i, v in enumerate(message):
            out.update(_flatten(v, f"{prefix}{i}."))
    else:
        out[prefix[:-1]] = message
    return out


def read_recording(path):
    """A run's MCAP recording: {"channels": {topic: DataFrame}, "metadata": {name: {key:
    value}}, "schemas": {topic: schema name}}. Each DataFrame has one row per message, its
    ``log_time_s`` and the message's fields flattened (``position.x``, ``q.0`` …)."""
    channels, metadata = _native.read_recording(os.fspath(path))
    frames, schemas = {}, {}
    for topic, schema, times, texts in channels:
        rows = [_flatten(json.loads(t)) for t in texts]
        df = pd.DataFrame.from_records(rows)
        df.insert(0, "log_time_s", np.asarray(times, dtype=np.float64) * 1e-9)
        frames[topic] = df
        schemas[topic] = schema
    return {"channels": frames, "metadata": metadata, "schemas": schemas}
