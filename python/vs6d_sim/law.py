"""A visual-servoing law written in Python, with the shape of the Rust ``Law`` trait."""

from __future__ import annotations

from typing import Any, Optional, Union

import numpy as np
import numpy.typing as npt

#: The ``ctx`` dict: ``left`` and ``right`` (each ``K``, ``R``, ``t``, ``width``, ``height``)
#: and ``marker_corners``.
Context = dict[str, Any]
#: What :meth:`Law.evaluate` returns: (s, e, J_img) or (s, e, J_img, unused_corners).
Evaluation = Union[
    tuple[npt.ArrayLike, npt.ArrayLike, npt.ArrayLike],
    tuple[npt.ArrayLike, npt.ArrayLike, npt.ArrayLike, list[int]],
]


class Law:
    """Subclass this and pass an instance as ``run(..., extra_laws={"name": MyLaw()})``.

    The loop calls :meth:`set_goal` at each goal and :meth:`evaluate` every law tick (the
    estimate period), then does what it does for a built-in law: J_s = J_img · J(q) of the
    marker centre, q̇_r = −λ J_s⁺ e (exactly inverted for 6 features, damped otherwise), the
    sliding-mode controller, the plant, the cameras, recording, metrics and claims.

    ``ctx`` is a dict: ``left`` and ``right`` (the controller's camera model: ``K`` 3×3,
    ``R`` 3×3 and ``t`` (3,) of X_cam = R·X_base + t, ``width``, ``height``) and
    ``marker_corners`` (4×3, the corners in the marker frame, m). ``obs`` is a (2, 4, 2)
    array: camera (left, right) × corner 1–4 × (u, v) px, NaN where a corner is not seen.

    Set ``dim`` (the number of features) and implement :meth:`features` and :meth:`j_img`;
    override :meth:`error`, :meth:`units` or :meth:`evaluate` for more. Raise
    ``vs6d_sim.LawUnavailable`` when there is no usable output (the loop holds q̇_r at zero, as
    for a built-in law that lost its corners); any other exception stops the batch and is
    raised from ``run``.
    """

    #: Number of features.
    dim: Optional[int] = None
    #: The goal's features, set by :meth:`set_goal` (shape (dim,)).
    s_goal: npt.NDArray[np.float64]

    def features(self, ctx: Context, obs: npt.NDArray[np.float64]) -> npt.ArrayLike:
        """The feature vector s, shape (dim,)."""
        raise NotImplementedError("a vs6d_sim.Law implements features(ctx, obs)")

    def j_img(self, ctx: Context, obs: npt.NDArray[np.float64]) -> npt.ArrayLike:
        """J_img = ∂e/∂V at ``obs``, shape (dim, 6), V = [v; ω] of the marker centre in the
        base frame."""
        raise NotImplementedError("a vs6d_sim.Law implements j_img(ctx, obs)")

    def error(self, ctx: Context, s: npt.NDArray[np.float64]) -> npt.ArrayLike:
        """The error e from the features s (default s − s_goal)."""
        return s - self.s_goal

    def units(self) -> npt.ArrayLike:
        """A typical magnitude of each feature, to scale the sliding-mode terms (default 1)."""
        if self.dim is None:
            raise NotImplementedError("a vs6d_sim.Law sets dim, its number of features")
        return np.ones(self.dim)

    def set_goal(self, ctx: Context, desired: npt.NDArray[np.float64]) -> None:
        """Fix the goal from the desired observation (default: s_goal = features(desired))."""
        self.s_goal = np.asarray(self.features(ctx, desired), dtype=float)

    def evaluate(self, ctx: Context, obs: npt.NDArray[np.float64]) -> Evaluation:
        """(s, e, J_img) at the current observation, or (s, e, J_img, unused_corners)."""
        s = np.asarray(self.features(ctx, obs), dtype=float)
        return s, self.error(ctx, s), self.j_img(ctx, obs)
