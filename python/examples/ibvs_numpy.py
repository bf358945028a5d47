"""Stereo IBVS (src/laws/ibvs.rs, current interaction matrix) re-implemented in numpy, run on
Test 1 beside the built-in law; prints the largest joint-angle difference over the run.

    python python/examples/ibvs_numpy.py [scenarios/test1_large_motion.toml]
"""

import sys

import numpy as np

import vs6d_sim


def triangulate(cams, px):
    """Linear triangulation (unit DLT rows), then Gauss–Newton on the reprojection error."""
    n, b = np.zeros((3, 3)), np.zeros(3)
    for c, p in zip(cams, px):
        k, rt = c["K"], np.column_stack([c["R"], c["t"]])
        x = ((p[0] - k[0, 2]) / k[0, 0], (p[1] - k[1, 2]) / k[1, 1])
        for j in range(2):
            row = x[j] * rt[2] - rt[j]
            row = row / np.linalg.norm(row)
            n += np.outer(row[:3], row[:3])
            b -= row[:3] * row[3]
    point = np.linalg.solve(n, b)

    def residuals(X):  # reprojection residuals and their Jacobians, per camera
        for c, p in zip(cams, px):
            k, xc = c["K"], c["R"] @ X + c["t"]
            r = np.array([k[0, 0] * xc[0] / xc[2] + k[0, 2], k[1, 1] * xc[1] / xc[2] + k[1, 2]]) - p
            yield r, pinhole_jacobian(k, xc) @ c["R"]

    cost = sum(r @ r for r, _ in residuals(point))
    for _ in range(20):
        terms = list(residuals(point))
        normal, gradient = sum(j.T @ j for _, j in terms), sum(j.T @ r for r, j in terms)
        step = -np.linalg.inv(normal) @ gradient
        candidate = point + step
        next_cost = sum(r @ r for r, _ in residuals(candidate))
        if np.isnan(next_cost) or next_cost > cost:
            break
        point, cost = candidate, next_cost
        if np.linalg.norm(step) < 1e-13 * (1.0 + np.linalg.norm(point)):
            break
    return point


def pinhole_jacobian(k, xc):
    """∂(u, v)/∂X_cam."""
    x, y, z = xc
    return np.array([[k[0, 0] / z, 0, -k[0, 0] * x / z**2], [0, k[1, 1] / z, -k[1, 1] * y / z**2]])


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


class IbvsNumpy(vs6d_sim.Law):
    """16 stacked pixels (left u1 v1 … v4, right …); J_img of each point from its stereo depth."""

    dim = 16

    def units(self):
        return np.full(16, 10.0)

    def features(self, ctx, obs):
        return obs.reshape(16)

    def j_img(self, ctx, obs):
        if np.isnan(obs).any():  # the built-in law places a lost corner from the others
            raise vs6d_sim.LawUnavailable("a corner is lost; this example needs all eight")
        cams = (ctx["left"], ctx["right"])
        points = [triangulate(cams, obs[:, i]) for i in range(4)]
        centre = sum(points) / 4.0
        rows = []
        for c in cams:
            for p in points:
                lever = np.hstack([np.eye(3), -skew(p - centre)])
                rows.append(pinhole_jacobian(c["K"], c["R"] @ p + c["t"]) @ c["R"] @ lever)
        return np.vstack(rows)


def main(scenario="scenarios/test1_large_motion.toml"):
    r = vs6d_sim.run(scenario, laws=["ibvs", "ibvs_numpy"], extra_laws={"ibvs_numpy": IbvsNumpy()})
    rust, py = r.run("ibvs"), r.run("ibvs_numpy")
    assert rust.q.shape == py.q.shape, (rust.q.shape, py.q.shape)
    diff = float(np.max(np.abs(rust.q - py.q)))
    status = {x["law"]: x["status"] for x in r.summary["runs"]}
    print(f"{len(rust.t)} samples over {rust.t[-1]:.1f} s; status: {status}")
    print(f"largest |q_numpy − q_rust| over the run: {diff:.3e} rad")
    return diff


if __name__ == "__main__":
    sys.exit(0 if main(*sys.argv[1:]) <= 1e-6 else 1)
