"""The package's functions: run, check, sweep, read_recording."""

from __future__ import annotations

import io
import json
import os
from collections.abc import Iterable
from typing import TYPE_CHECKING, Any, Optional, Tuple, TypedDict, Union

import numpy as np
import pandas as pd

from . import _native, packaged
from .result import Result, Run
from .scenario_arg import ScenarioLike, scenario_arg

if TYPE_CHECKING:
    from .law import Law

#: A file system path.
StrPath = Union[str, os.PathLike[str]]


class Recording(TypedDict):
    """What :func:`read_recording` returns."""

    channels: dict[str, pd.DataFrame]
    metadata: dict[str, dict[str, str]]
    schemas: dict[str, str]


def run(
    scenario: ScenarioLike,
    laws: Optional[Iterable[str]] = None,
    out: Optional[StrPath] = None,
    jobs: Optional[int] = None,
    extra_laws: Optional[dict[str, Law]] = None,
    base: Optional[StrPath] = None,
) -> Result:
    """Run every law × variant of a scenario, as ``vs6d-sim run`` does.

    scenario: a path, the name of a packaged scenario (``"test1_large_motion"``, see
    :func:`scenarios`; a bare name that is no file here), TOML text, or a dict (a parsed
    scenario file). Text and dicts stand for the file ``base`` (default ``./scenario.toml``):
    errors name it, its relative paths (``include``, the URDF) resolve against its folder and
    its stem is the default name.
    laws: the laws to run, in order (default: the scenario's list, then ``extra_laws``).
    out: a directory for ``summary.json`` and one MCAP per run (default: nothing written).
    jobs: worker threads (default: all cores); results are identical whatever the number.
    extra_laws: {name: vs6d_sim.Law instance}; each run servoes with its own deep copy.

    Returns a :class:`Result`. Raises ScenarioError (file:line: field: reason) for a bad
    scenario, ValueError for a bad argument (an unknown scenario name: the message lists the
    packaged ones), Vs6dError for other library errors, and any exception a Python law raised.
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
    runs = [None if a is None else Run(a) for a in arrays]
    return Result(json.loads(summary), runs)


def check(scenario: ScenarioLike, base: Optional[StrPath] = None) -> dict[str, Any]:
    """Validate, solve and plan a scenario without simulating (``vs6d-sim check --json``):
    a dict with its endpoints, run names and the resolved scenario. Raises as :func:`run`."""
    kind, value = scenario_arg(scenario)
    checked: dict[str, Any] = json.loads(_native.check(kind, value, None if base is None else os.fspath(base)))
    return checked


def sweep(
    file: StrPath,
    samples: Optional[int] = None,
    shard: Union[Tuple[int, int], str, None] = None,
    jobs: Optional[int] = None,
) -> pd.DataFrame:
    """Run a sweep file's samples (``vs6d-sim sweep``): a DataFrame of the shard CSV's
    columns, one row per sample × law × variant. file: a path, or the name of a packaged
    sweep (``"smoke"``, see :func:`sweeps`). shard: (K, N) or "K/N" (default the whole
    sweep); samples overrides the file's count. ``df.attrs["undrawn"]`` lists the samples no
    draw could make."""
    if shard is None:
        k, n = 0, 1
    elif isinstance(shard, str):
        try:
            k, n = (int(x) for x in shard.split("/"))
        except ValueError:
            raise ValueError(f"shard {shard!r}: expected K/N with 0 ≤ K < N, e.g. 0/4") from None
    else:
        k, n = shard
    path = os.fspath(file)
    if packaged.is_bare_name(path):
        path = str(packaged.sweep_path(path))
    csv, undrawn = _native.sweep(path, samples, (k, n), jobs)
    df = pd.read_csv(io.StringIO(csv))
    df.attrs["undrawn"] = list(undrawn)
    return df


def _flatten(message: Any, prefix: str = "") -> dict[str, Any]:
    """A JSON message as flat columns: nested objects joined by '.', lists by index."""
    out: dict[str, Any] = {}
    if isinstance(message, dict):
        for k, v in message.items():
            out.update(_flatten(v, f"{prefix}{k}."))
    elif isinstance(message, list):
        for i, v in enumerate(message):
            out.update(_flatten(v, f"{prefix}{i}."))
    else:
        out[prefix[:-1]] = message
    return out


def read_recording(path: StrPath) -> Recording:
    """A run's MCAP recording: {"channels": {topic: DataFrame}, "metadata": {name: {key:
    value}}, "schemas": {topic: schema name}}. Each DataFrame has one row per message, its
    ``log_time_s`` and the message's fields flattened (``position.x``, ``q.0`` …)."""
    channels, metadata = _native.read_recording(os.fspath(path))
    frames: dict[str, pd.DataFrame] = {}
    schemas: dict[str, str] = {}
    for topic, schema, times, texts in channels:
        rows = [_flatten(json.loads(t)) for t in texts]
        df = pd.DataFrame.from_records(rows)
        df.insert(0, "log_time_s", np.asarray(times, dtype=np.float64) * 1e-9)
        frames[topic] = df
        schemas[topic] = schema
    return {"channels": frames, "metadata": metadata, "schemas": schemas}
