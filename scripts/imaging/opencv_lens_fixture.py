"""Writes tests/common/opencv_lens.json: OpenCV's own projection (cv2.projectPoints) and
undistortion (cv2.undistortPointsIter, iterated to convergence) of random points through
random Brown–Conrady lenses (k1, k2, p1, p2, k3), which tests/lens_opencv.rs compares with
vision::Distortion to 1e-9 px. Run with opencv-python-headless installed
(scripts/imaging/install_python.sh); python/tests/test_lens_opencv.py makes the same
comparison live."""

import json
import sys

import cv2
import numpy as np



def undistort_iterated(src, k, d, p, criteria):
    """cv2.undistortPointsIter (OpenCV 4), which OpenCV 5 folded into undistortPoints."""
    if hasattr(cv2, "undistortPointsIter"):
        return cv2.undistortPointsIter(src, k, d, None, p, criteria)
    return cv2.undistortPoints(src, k, d, None, None, p, criteria)


rng = np.random.default_rng(34)
criteria = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 1000, 1e-16)
cases = []
for _ in range(20):
    fx, fy = rng.uniform(400.0, 1200.0, 2)
    cx, cy = rng.uniform(250.0, 400.0), rng.uniform(180.0, 300.0)
    k1, k2, k3 = rng.uniform(-0.4, 0.1), rng.uniform(-0.1, 0.2), rng.uniform(-0.05, 0.05)
    p1, p2 = rng.uniform(-2e-3, 2e-3, 2)
    z = rng.uniform(0.3, 3.0, 50)
    xy = rng.uniform(-0.45, 0.45, (50, 2)) * z[:, None]
    points = np.column_stack([xy, z])
    k = np.array([[fx, 0.0, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]])
    d = np.array([k1, k2, p1, p2, k3])
    seen, _ = cv2.projectPoints(points, np.zeros(3), np.zeros(3), k, d)
    ideal = undistort_iterated(seen.reshape(-1, 1, 2), k, d, k, criteria)
    cases.append({
        "intrinsics": [fx, fy, cx, cy],
        "distortion": d.tolist(),
        "points_cam": points.tolist(),
        "projected_px": seen.reshape(-1, 2).tolist(),
        "undistorted_px": ideal.reshape(-1, 2).tolist(),
    })
out = sys.argv[1] if len(sys.argv) > 1 else "tests/common/opencv_lens.json"
with open(out, "w") as f:
    json.dump({"opencv": cv2.__version__, "cases": cases}, f, indent=0)
    f.write("\n")
