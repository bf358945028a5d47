"""Types of the compiled module (python/src/lib.rs). Only vs6d_sim's own modules call it:
plain positional values in, plain data (JSON text, f64 bytes) out. tests/test_typing.py runs
mypy's stubtest against the built module, so this file cannot drift from it."""

from typing import Any, Optional

from .law import Law

__all__ = [
    "Vs6dError",
    "ScenarioError",
    "LawUnavailable",
    "run",
    "check",
    "sweep",
    "read_recording",
    "registered_laws",
    "scenario_files",
    "project_points",
    "undistort_points",
    "__version__",
]

__version__: str

class Vs6dError(Exception):
    """An error of the vs6d-sim library (the CLI's message)."""

class ScenarioError(Vs6dError):
    """A scenario or sweep file is malformed or asks for something impossible: file:line:
    field: reason."""

class LawUnavailable(Exception):
    """Raised by a Python law's evaluate (or set_goal) when it has no usable output now."""

def run(
    kind: str,
    value: str,
    base: Optional[str],
    laws: Optional[list[str]],
    out: Optional[str],
    jobs: Optional[int],
    extra_laws: Optional[dict[str, Law]],
    /,
) -> tuple[str, list[Optional[dict[str, Any]]]]:
    """(summary.json text, one dict per run: law, variant, and name → (f64 bytes, shape))."""

def check(kind: str, value: str, base: Optional[str], /) -> str:
    """`vs6d-sim check --json`'s text."""

def sweep(path: str, samples: Optional[int], shard: tuple[int, int], jobs: Optional[int], /) -> tuple[str, list[str]]:
    """(the shard's CSV text, the undrawn samples' messages)."""

def read_recording(
    path: str, /
) -> tuple[list[tuple[str, str, list[int], list[str]]], dict[str, dict[str, str]]]:
    """(channels as (topic, schema, log times ns, JSON texts), metadata name → key → value)."""

def registered_laws() -> list[str]:
    """The built-in laws' names, in the registry's order."""

def scenario_files(dir: str, /) -> list[str]:
    """The scenario files directly in ``dir`` (those no other file there includes), sorted."""

def project_points(points_cam: list[list[float]], intrinsics: list[float], distortion: list[float], /) -> list[list[float]]:
    """Pixels [u, v] of camera-frame points through a lens with OpenCV's (k1, k2, p1, p2, k3)."""

def undistort_points(pixels: list[list[float]], intrinsics: list[float], distortion: list[float], /) -> list[list[float]]:
    """The ideal (pinhole) pixels [u, v] of pixels seen through the lens (iterated to convergence)."""
