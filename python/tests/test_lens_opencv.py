"""The camera model's lens distortion against OpenCV: projection with cv2.projectPoints and
undistortion with cv2.undistortPointsIter, both to 1e-9 px over random points and random
Brown–Conrady coefficients (k1, k2, p1, p2, k3)."""

import os

import numpy as np
import pytest

from vs6d_sim import _native

try:
    import cv2

    HAVE_CV2 = True
except ImportError:  # pragma: no cover - CI installs it (scripts/imaging/install_python.sh)
    HAVE_CV2 = False
    if os.environ.get("CI") == "true":
        raise

pytestmark = pytest.mark.skipif(not HAVE_CV2, reason="opencv-python-headless is not installed")


def random_case(rng: np.random.Generator) -> tuple[np.ndarray, list[float], list[float]]:
    fx, fy = rng.uniform(400.0, 1200.0, 2)
    cx, cy = rng.uniform(250.0, 400.0), rng.uniform(180.0, 300.0)
    k1, k2, k3 = rng.uniform(-0.4, 0.1), rng.uniform(-0.1, 0.2), rng.uniform(-0.05, 0.05)
    p1, p2 = rng.uniform(-2e-3, 2e-3, 2)
    z = rng.uniform(0.3, 3.0, 200)
    xy = rng.uniform(-0.45, 0.45, (200, 2)) * z[:, None]
    points = np.column_stack([xy, z])
    return points, [fx, fy, cx, cy], [k1, k2, p1, p2, k3]


def camera_matrix(k: list[float]) -> np.ndarray:
    fx, fy, cx, cy = k
    return np.array([[fx, 0.0, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]])


def undistort_iterated(src: np.ndarray, k: np.ndarray, d: np.ndarray, p: np.ndarray, criteria: tuple) -> np.ndarray:
    """cv2.undistortPointsIter (OpenCV 4), which OpenCV 5 folded into undistortPoints."""
    if hasattr(cv2, "undistortPointsIter"):
        return cv2.undistortPointsIter(src, k, d, None, p, criteria)
    return cv2.undistortPoints(src, k, d, None, None, p, criteria)


def test_projection_matches_cv2_project_points() -> None:
    rng = np.random.default_rng(34)
    worst = 0.0
    for _ in range(50):
        points, k, d = random_case(rng)
        ours = np.array(_native.project_points(points.tolist(), k, d))
        cv, _ = cv2.projectPoints(points, np.zeros(3), np.zeros(3), camera_matrix(k), np.array(d))
        worst = max(worst, float(np.abs(ours - cv.reshape(-1, 2)).max()))
    print(f"projection: worst difference to cv2.projectPoints {worst:.3e} px")
    assert worst <= 1e-9


def test_undistortion_matches_cv2_undistort_points() -> None:
    rng = np.random.default_rng(35)
    worst = 0.0
    criteria = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 1000, 1e-16)
    for _ in range(50):
        points, k, d = random_case(rng)
        seen = np.array(_native.project_points(points.tolist(), k, d))
        ours = np.array(_native.undistort_points(seen.tolist(), k, d))
        kk = camera_matrix(k)
        cv = undistort_iterated(seen.reshape(-1, 1, 2), kk, np.array(d), kk, criteria)
        worst = max(worst, float(np.abs(ours - cv.reshape(-1, 2)).max()))
        # And the inverse is the inverse: back to the ideal pinhole pixels.
        ideal = points[:, :2] / points[:, 2:] * [k[0], k[1]] + [k[2], k[3]]
        assert float(np.abs(ours - ideal).max()) <= 1e-9
    print(f"undistortion: worst difference to cv2.undistortPointsIter {worst:.3e} px")
    assert worst <= 1e-9
