"""The scenario and sweep files the package carries, by bare name.

The wheel holds the checkout's ``scenarios/`` and ``urdf/`` as ``vs6d_sim/data/`` (copied by
python/build.rs), side by side as in the checkout, so each file's relative paths
(``include = "common.toml"``, ``urdf = "../urdf/tx90.urdf"``, a sweep's ``base``) resolve in
the installed copy. A package imported from the checkout itself (``maturin develop``, an
editable install) has no ``data/`` and uses the checkout's folders.
"""

from __future__ import annotations

import os
from pathlib import Path

from . import _native

_HERE = Path(__file__).resolve().parent


def data_dir() -> Path:
    """The folder holding ``scenarios/`` (with ``scenarios/sweeps/``) and ``urdf/``: the
    package's ``data/``, or the checkout's root when the package is imported from there."""
    for root in (_HERE / "data", _HERE.parent.parent):
        if (root / "scenarios").is_dir() and (root / "urdf").is_dir():
            return root
    raise FileNotFoundError(
        f"{_HERE / 'data'}: the package has no scenario files (a wheel built without "
        "python/build.rs's data?); reinstall with `pip install ./python`"
    )


def scenarios() -> list[str]:
    """The packaged scenarios' names, sorted: the ``*.toml`` files of ``scenarios/`` that no
    other file there includes (``common.toml`` is a shared part, not a scenario): the arm
    scenarios ``make`` and the golden test find, and the kinematic ones
    (``[plant] kind = "kinematic"``). Each runs by name: ``vs6d_sim.run(name)``."""
    return [Path(f).stem for f in _native.scenario_files(str(data_dir() / "scenarios"))]


def sweeps() -> list[str]:
    """The packaged sweep files' names, sorted; each runs by name: ``vs6d_sim.sweep(name)``."""
    return sorted(p.stem for p in (data_dir() / "scenarios" / "sweeps").glob("*.toml"))


def _named(name: str, folder: Path, known: list[str], what: str) -> Path:
    stem = name[: -len(".toml")] if name.endswith(".toml") else name
    if stem in known:
        return folder / f"{stem}.toml"
    raise ValueError(f"{what} {name!r}: no such file here, nor a packaged {what}; packaged: {', '.join(known)}")


def scenario_path(name: str) -> Path:
    """The file of the packaged scenario ``name`` (with or without ``.toml``), to read or copy.
    Raises ValueError, listing the packaged names, for an unknown one."""
    return _named(name, data_dir() / "scenarios", scenarios(), "scenario")


def sweep_path(name: str) -> Path:
    """The file of the packaged sweep ``name`` (with or without ``.toml``). Raises ValueError,
    listing the packaged names, for an unknown one."""
    return _named(name, data_dir() / "scenarios" / "sweeps", sweeps(), "sweep")


def is_bare_name(arg: str) -> bool:
    """Whether a str argument names a packaged file rather than a path: no file of that name
    exists here and it has no folder part (``test1_large_motion``, ``smoke.toml``)."""
    separators = [s for s in ("/", os.sep, os.altsep) if s]
    return arg != "" and not any(s in arg for s in separators) and not os.path.exists(arg)
