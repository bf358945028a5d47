"""The project's own robot model against Pinocchio, for the TX90, the UR5 and the Panda.

For each arm, at 1,000 random states (q uniform within the joint limits, q̇ and τ random),
`vs6d-sim robot --urdf FILE --frame NAME --json` must agree with Pinocchio 4 on the frame's
pose, its Jacobian, M(q), the bias torque C(q, q̇)q̇ + g(q), g(q), and the forward dynamics of
the model and of the rapier plant (Pinocchio's ABA).

Conventions, compared like with like:
- the project's Jacobian is [v; ω] in base axes with v the frame origin's velocity, which is
  Pinocchio's LOCAL_WORLD_ALIGNED (not WORLD, whose v is at the world origin);
- the project adds each drive's armature (J_m·N² from its `<transmission>`) to M's diagonal;
  Pinocchio does not read it from a URDF, so the armature the CLI prints is copied into
  `model.armature`, which Pinocchio's CRBA, RNEA and ABA include;
- fixed joints: Pinocchio merges a fixed child's inertia into its parent body as the project
  does, and keeps it as a frame of the same name;
- the Panda's gripper: the project locks its two prismatic fingers at q = 0 and merges them
  into the last link; Pinocchio's `buildReducedModel` locks the same joints at the same q.

The UR5 and Panda URDFs come from scripts/robots.sh (PyPI's example-robot-data), in $VS6D_ROBOTS
(default target/robots). python/ci.sh sets VS6D_REQUIRE_PINOCCHIO=1, so that there a missing
Pinocchio or URDF fails instead of skipping.
"""

import json
import os
import pathlib
import subprocess
import xml.etree.ElementTree as ET
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from conftest import REPO, cli_binary

REQUIRED = os.environ.get("VS6D_REQUIRE_PINOCCHIO") == "1"
try:
    import pinocchio as pin
except ImportError:
    if REQUIRED:
        raise
    pytest.skip("Pinocchio is not installed: scripts/robots.sh VENV", allow_module_level=True)

CACHE = pathlib.Path(os.environ.get("VS6D_ROBOTS", REPO / "target" / "robots"))
SAMPLES = 1000
TOLERANCE = 1e-9
# (label, URDF, frame compared): the TX90's marker (the frame the controller servoes), the
# UR5's tool0 (a fixed frame on the last link, rotated from it) and the Panda's hand (fixed
# on its flange link8, which is fixed on link7; seven joints).
ROBOTS = [
    ("tx90", REPO / "urdf" / "tx90.urdf", "marker"),
    ("ur5", CACHE / "ur5_robot.urdf", "tool0"),
    ("panda", CACHE / "panda.urdf", "panda_hand"),
]


def arm_model(urdf: pathlib.Path):
    """Pinocchio's model of the arm: its prismatic joints (a gripper's fingers) locked at 0."""
    model = pin.buildModelFromUrdf(str(urdf))
    prismatic = [j.get("name") for j in ET.parse(urdf).getroot().iter("joint") if j.get("type") == "prismatic"]
    fingers = [model.getJointId(name) for name in prismatic if model.existJointName(name)]
    if not fingers:
        return model
    return pin.buildReducedModel(model, fingers, pin.neutral(model))


def urdf_or_skip(path: pathlib.Path) -> pathlib.Path:
    if not path.exists():
        if REQUIRED:
            pytest.fail(f"{path}: missing; run scripts/robots.sh VENV")
        pytest.skip(f"{path}: missing; run scripts/robots.sh VENV")
    return path


def cli_or_skip() -> str:
    cli = cli_binary()
    if cli is None:
        if REQUIRED:
            pytest.fail("no vs6d-sim binary: cargo build --release")
        pytest.skip("no vs6d-sim binary: cargo build --release")
    return cli


def vs6d_robot(cli, urdf, frame, q, qd, tau):
    def join(v):
        return ",".join(repr(float(x)) for x in v)  # repr: exact round trip

    args = [cli, "robot", "--urdf", str(urdf), "--q", join(q), "--qd", join(qd), "--tau", join(tau), "--json"]
    if frame is not None:
        args[2:2] = ["--frame", frame]
    out = subprocess.run(args, capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def states(model, rng):
    lower, upper = model.lowerPositionLimit, model.upperPositionLimit
    for _ in range(SAMPLES):
        # Strictly inside the limits: the CLI rejects a q outside them.
        q = lower + (upper - lower) * rng.uniform(1e-6, 1 - 1e-6, model.nq)
        yield q, rng.uniform(-2.0, 2.0, model.nv), rng.uniform(-50.0, 50.0, model.nv)


def pinocchio_at(model, data, fid, q, qd, tau):
    pin.framesForwardKinematics(model, data, q)
    m = pin.crba(model, data, q)
    m = np.triu(m) + np.triu(m, 1).T  # CRBA fills the upper triangle
    qdd = pin.aba(model, data, q, qd, tau).copy()
    return {
        "base_from_frame": data.oMf[fid].homogeneous.copy(),
        "jacobian_frame": pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED).copy(),
        "mass_matrix": m,
        "bias_torque": pin.nonLinearEffects(model, data, q, qd).copy(),
        "gravity_torque": pin.computeGeneralizedGravity(model, data, q).copy(),
        "qdd_model": qdd,
        "qdd_physics": qdd,  # the rapier plant's one-step acceleration
    }


@pytest.mark.parametrize("label,urdf,frame", ROBOTS, ids=[r[0] for r in ROBOTS])
def test_model_agrees_with_pinocchio(label, urdf, frame, capsys):
    urdf, cli = urdf_or_skip(urdf), cli_or_skip()
    model = arm_model(urdf)
    assert model.nq == model.nv == (7 if label == "panda" else 6), f"{label}: {model.nq} joints"
    assert model.existFrame(frame), f"{label}: Pinocchio has no frame {frame}"
    fid = model.getFrameId(frame)
    rng = np.random.default_rng(33)
    samples = list(states(model, rng))
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        ours = list(pool.map(lambda s: vs6d_robot(cli, urdf, frame, *s), samples))
    assert ours[0]["joints"] == [n for n in model.names[1:]], "the same joints in the same order"
    model.armature = np.array(ours[0]["armature"])
    data = model.createData()
    worst: dict[str, float] = {}
    for (q, qd, tau), got in zip(samples, ours):
        expected = pinocchio_at(model, data, fid, q, qd, tau)
        for key, value in expected.items():
            err = float(np.max(np.abs(np.array(got[key]) - value)))
            worst[key] = max(worst.get(key, 0.0), err)
    with capsys.disabled():
        print(f"\n{label} ({frame}), {SAMPLES} states, max |vs6d-sim − Pinocchio|:")
        for key, err in worst.items():
            print(f"  {key:16s} {err:.2e}")
    for key, err in worst.items():
        assert err <= TOLERANCE, f"{label}: {key} differs from Pinocchio by {err:.3e} > {TOLERANCE:g}"


@pytest.mark.parametrize(
    "label,urdf,default",
    [("tx90", ROBOTS[0][1], "flange"), ("ur5", ROBOTS[1][1], "wrist_3_link"), ("panda", ROBOTS[2][1], "panda_link7")],
)
def test_default_frame_is_flange_else_the_last_link(label, urdf, default):
    urdf, cli = urdf_or_skip(urdf), cli_or_skip()
    model = arm_model(urdf)
    q = (model.lowerPositionLimit + model.upperPositionLimit) / 2 + 0.3
    zero = np.zeros(model.nv)
    got = vs6d_robot(cli, urdf, None, q, zero, zero)
    assert got["frame"] == default
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    expected = data.oMf[model.getFrameId(default)].homogeneous
    assert np.max(np.abs(np.array(got["base_from_frame"]) - expected)) <= TOLERANCE
