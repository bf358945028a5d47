"""A batch's result: the summary (summary.json as dicts) and each run's arrays."""

from __future__ import annotations

from typing import Any, Optional

import numpy as np
import numpy.typing as npt
import pandas as pd

#: A float64 numpy array (shapes are in each array's description).
FloatArray = npt.NDArray[np.float64]

# The arrays of a run, by name: (what it is, per-sample column names or None for a law-sized
# vector). One row per recorded instant.
ARRAYS = {
    "t": "simulated time (s), shape (n,)",
    "q": "joint angles (rad), (n, 6)",
    "qd": "joint velocities q̇ (rad/s), (n, 6)",
    "tau": "torque the plant applied (N·m), (n, 6)",
    "tau_command": "commanded torque (N·m), (n, 6)",
    "qd_r": "joint-velocity reference q̇_r (rad/s), (n, 6)",
    "left_px": "true pixels of corners 1–4, left camera (px), (n, 4, 2), NaN when out",
    "right_px": "true pixels, right camera (px), (n, 4, 2)",
    "marker_position": "marker centre in the base frame (m), (n, 3)",
    "marker_orientation": "marker orientation, quaternion x y z w, (n, 4)",
    "twist": "marker twist [v; ω] in the base frame, (n, 6)",
    "s": "the law's features at its last update, (n, dim)",
    "e": "the law's error e at its last update, (n, dim)",
    "xdot_r": "the task-space reference ẋ_r, (n, dim)",
    "command_ratio": "ρ = ‖J_s J_s⁺ e‖/‖e‖ at the last law update, (n,)",
    "goal": "index of the goal in force, (n,)",
    "marker_in_camera": "kinematic runs: the marker in the left camera, cMo, x y z qx qy qz qw, one row per law tick, (n, 7)",
    "camera_twist": "kinematic runs: the left camera's commanded twist [v; ω] in its frame, before the speed limits, (n, 6)",
    "saturation": "kinematic runs: the scale the speed limits applied to camera_twist (1: none), (n,)",
    "pixel_error_px": "kinematic runs: the largest corner error against the goal over the images (px), (n,)",
    "body_pose": "kinematic runs: the moving body (camera eye-in-hand, marker eye-to-hand) in the world, x y z qx qy qz qw, (n, 7)",
}

#: The arrays only a kinematic run has.
KINEMATIC_ONLY = ["marker_in_camera", "camera_twist", "saturation", "pixel_error_px", "body_pose"]

#: The arrays only an arm run has (a kinematic run has no joints, torques or controller).
ARM_ONLY = ["q", "qd", "tau", "tau_command", "qd_r", "marker_position", "marker_orientation", "twist", "xdot_r", "command_ratio", "goal"]


class Run:
    """One run's trajectory as numpy arrays (see ``ARRAYS`` for names and units), with its
    ``law`` and ``variant``. n is the number of recorded instants, dim the law's number of
    features. An arm run has every array but the kinematic ones; a kinematic run
    (``[plant] kind = "kinematic"``) has t, left_px, right_px, s, e and the kinematic ones, one
    row per law tick (``ARM_ONLY`` are absent: it has no arm)."""

    law: str
    """The law's name, e.g. ``"6dvs"``."""
    variant: str
    """The variant's name, ``"nominal"`` for the scenario as written."""
    arrays: dict[str, FloatArray]
    """Every array below, by name."""

    # One attribute per entry of ARRAYS, with the same description (tests/test_typing.py).
    t: FloatArray
    """simulated time (s), shape (n,)"""
    q: FloatArray
    """joint angles (rad), (n, 6)"""
    qd: FloatArray
    """joint velocities q̇ (rad/s), (n, 6)"""
    tau: FloatArray
    """torque the plant applied (N·m), (n, 6)"""
    tau_command: FloatArray
    """commanded torque (N·m), (n, 6)"""
    qd_r: FloatArray
    """joint-velocity reference q̇_r (rad/s), (n, 6)"""
    left_px: FloatArray
    """true pixels of corners 1–4, left camera (px), (n, 4, 2), NaN when out"""
    right_px: FloatArray
    """true pixels, right camera (px), (n, 4, 2)"""
    marker_position: FloatArray
    """marker centre in the base frame (m), (n, 3)"""
    marker_orientation: FloatArray
    """marker orientation, quaternion x y z w, (n, 4)"""
    twist: FloatArray
    """marker twist [v; ω] in the base frame, (n, 6)"""
    s: FloatArray
    """the law's features at its last update, (n, dim)"""
    e: FloatArray
    """the law's error e at its last update, (n, dim)"""
    xdot_r: FloatArray
    """the task-space reference ẋ_r, (n, dim)"""
    command_ratio: FloatArray
    """ρ = ‖J_s J_s⁺ e‖/‖e‖ at the last law update, (n,)"""
    goal: FloatArray
    """index of the goal in force, (n,)"""
    marker_in_camera: FloatArray
    """kinematic runs: the marker in the left camera, cMo, x y z qx qy qz qw, one row per law tick, (n, 7)"""
    camera_twist: FloatArray
    """kinematic runs: the left camera's commanded twist [v; ω] in its frame, before the speed limits, (n, 6)"""
    saturation: FloatArray
    """kinematic runs: the scale the speed limits applied to camera_twist (1: none), (n,)"""
    pixel_error_px: FloatArray
    """kinematic runs: the largest corner error against the goal over the images (px), (n,)"""
    body_pose: FloatArray
    """kinematic runs: the moving body (camera eye-in-hand, marker eye-to-hand) in the world, x y z qx qy qz qw, (n, 7)"""

    def __init__(self, arrays: dict[str, Any]) -> None:
        self.law = arrays.pop("law")
        self.variant = arrays.pop("variant")
        # Each array arrives as (native-endian float64 bytes, shape): a view, no copy.
        self.arrays = {
            name: np.frombuffer(buffer, dtype=np.float64).reshape(shape) for name, (buffer, shape) in arrays.items()
        }
        for name, value in self.arrays.items():
            setattr(self, name, value)

    @property
    def name(self) -> str:
        """The run's file stem: ``law`` for the nominal run, ``law-variant`` otherwise."""
        return self.law if self.variant == "nominal" else f"{self.law}-{self.variant}"

    def to_pandas(self) -> pd.DataFrame:
        """One row per recorded instant: t, q1…q6, qd1…, tau1…, tau_command1…, qd_r1…,
        left_u1, left_v1 … right_v4, marker x y z qx qy qz qw, twist vx … wz, s1…, e1…,
        xdot_r1…, command_ratio, goal; plus constant law and variant columns. A kinematic run:
        t, marker x y z qx qy qz qw (cMo), twist vx … wz (the camera's), saturation,
        pixel_error_px, the pixels, s1…, e1…."""
        if "q" not in self.arrays:
            return self._kinematic_pandas()
        cols: dict[str, Any] = {"t": self.t}
        for name in ["q", "qd", "tau", "tau_command", "qd_r"]:
            for j in range(6):
                cols[f"{name}{j + 1}"] = self.arrays[name][:, j]
        for side in ["left", "right"]:
            px = self.arrays[f"{side}_px"]
            for c in range(4):
                cols[f"{side}_u{c + 1}"] = px[:, c, 0]
                cols[f"{side}_v{c + 1}"] = px[:, c, 1]
        for i, axis in enumerate("xyz"):
            cols[f"marker_{axis}"] = self.marker_position[:, i]
        for i, axis in enumerate(["qx", "qy", "qz", "qw"]):
            cols[f"marker_{axis}"] = self.marker_orientation[:, i]
        for i, axis in enumerate(["vx", "vy", "vz", "wx", "wy", "wz"]):
            cols[f"twist_{axis}"] = self.twist[:, i]
        for name in ["s", "e", "xdot_r"]:
            a = self.arrays[name]
            for i in range(a.shape[1]):
                cols[f"{name}{i + 1}"] = a[:, i]
        cols["command_ratio"] = self.command_ratio
        cols["goal"] = self.goal.astype(np.int64)
        df = pd.DataFrame(cols)
        df.insert(0, "variant", self.variant)
        df.insert(0, "law", self.law)
        return df

    def _kinematic_pandas(self) -> pd.DataFrame:
        cols: dict[str, Any] = {"t": self.t}
        for i, axis in enumerate(["x", "y", "z", "qx", "qy", "qz", "qw"]):
            cols[f"marker_{axis}"] = self.marker_in_camera[:, i]
        for i, axis in enumerate(["vx", "vy", "vz", "wx", "wy", "wz"]):
            cols[f"twist_{axis}"] = self.camera_twist[:, i]
        cols["saturation"] = self.saturation
        cols["pixel_error_px"] = self.pixel_error_px
        for side in ["left", "right"]:
            px = self.arrays[f"{side}_px"]
            for c in range(4):
                cols[f"{side}_u{c + 1}"] = px[:, c, 0]
                cols[f"{side}_v{c + 1}"] = px[:, c, 1]
        for name in ["s", "e"]:
            a = self.arrays[name]
            for i in range(a.shape[1]):
                cols[f"{name}{i + 1}"] = a[:, i]
        df = pd.DataFrame(cols)
        df.insert(0, "variant", self.variant)
        df.insert(0, "law", self.law)
        return df

    def __repr__(self) -> str:
        return f"Run({self.name!r}, {len(self.t)} samples)"


class Result:
    """A batch: ``summary`` (the data of summary.json, as dicts and lists) and ``runs`` (one
    :class:`Run` per summary run, in its order; None for a run that could not start)."""

    summary: dict[str, Any]
    """summary.json's data: ``scenario``, ``runs`` (one dict of metrics per run), ``claims``
    (each with ``text``, ``law``, ``reproduced`` …), ``provenance``."""
    runs: list[Optional[Run]]
    """One :class:`Run` per entry of ``summary["runs"]``, in its order."""

    def __init__(self, summary: dict[str, Any], runs: list[Optional[Run]]) -> None:
        self.summary = summary
        self.runs = runs

    def run(self, law: str, variant: str = "nominal") -> Run:
        """The run of ``law`` and ``variant``."""
        for r in self.runs:
            if r is not None and r.law == law and r.variant == variant:
                return r
        names = [r.name for r in self.runs if r is not None]
        raise KeyError(f"no run {law}/{variant}; runs: {', '.join(names)}")

    def to_pandas(self) -> list[Optional[pd.DataFrame]]:
        """One tidy DataFrame per run (see :meth:`Run.to_pandas`), in the summary's order."""
        return [None if r is None else r.to_pandas() for r in self.runs]

    def __repr__(self) -> str:
        return f"Result({self.summary['scenario']!r}, {len(self.runs)} runs)"
