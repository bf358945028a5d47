"""What the Rust loop calls around a Python law: numpy arrays in, f64 bytes out, with the
shapes checked and the messages naming the law."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .law import Context, Law


def context(left: Sequence[float], right: Sequence[float], corners: Sequence[float]) -> Context:
    """The ctx dict from the camera parameters [fx, fy, cx, cy, width, height, R (9, row-major),
    t (3)] of each camera and the 12 marker-corner coordinates."""

    def camera(p: Sequence[float]) -> dict[str, object]:
        fx, fy, cx, cy, width, height = p[:6]
        return {
            "K": np.array([[fx, 0.0, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]]),
            "R": np.array(p[6:15]).reshape(3, 3),
            "t": np.array(p[15:18]),
            "width": int(width),
            "height": int(height),
        }

    return {"left": camera(left), "right": camera(right), "marker_corners": np.array(corners).reshape(4, 3)}


def observation(buffer: bytes) -> npt.NDArray[np.float64]:
    """The (2, 4, 2) observation array over the loop's bytes (NaN where a corner is unseen)."""
    return np.frombuffer(buffer, dtype=np.float64).reshape(2, 4, 2)


def set_goal(law: Law, ctx: Context, buffer: bytes) -> None:
    law.set_goal(ctx, observation(buffer))


def units(law: Law, name: str, dim: int) -> bytes:
    u = np.ascontiguousarray(law.units(), dtype=np.float64).reshape(-1)
    if u.shape != (dim,):
        raise ValueError(f"law {name!r}: units() has {u.size} values, dim is {dim}")
    return u.tobytes()


def evaluate(law: Law, name: str, dim: int, ctx: Context, buffer: bytes) -> tuple[bytes, bytes, bytes, list[int]]:
    """(s, e, J_img bytes, unused corners) of ``law.evaluate``, checked against ``dim``."""
    out = law.evaluate(ctx, observation(buffer))
    if not isinstance(out, tuple) or len(out) not in (3, 4):
        raise ValueError(f"law {name!r}: evaluate must return (s, e, J_img) or (s, e, J_img, unused_corners)")
    s, e, j = (np.ascontiguousarray(x, dtype=np.float64) for x in out[:3])
    for what, v in (("s", s), ("e", e)):
        if v.shape != (dim,):
            raise ValueError(f"law {name!r}: evaluate: {what} has shape {list(v.shape)}, expected [{dim}]")
    if j.shape != (dim, 6):
        raise ValueError(f"law {name!r}: evaluate: J_img is {list(j.shape)}, expected [{dim}, 6]")
    unused = [int(c) for c in out[3]] if len(out) == 4 else []
    if any(not 0 <= c <= 3 for c in unused):
        raise ValueError(f"law {name!r}: evaluate: unused corners {unused} are not 0–3")
    return s.tobytes(), e.tobytes(), j.tobytes(), unused
