#!/usr/bin/env python3
"""MuJoCo's mj_step on the project's TX90, for comparison with `vs6d-sim bench`'s physics_step_us.

Loads urdf/tx90.urdf with MuJoCo's URDF importer, disables contacts (the plant has no colliders)
and the URDF friction's constraint rows (the plant's friction is a torque), sets a 1 ms Euler step, places the arm at the bench's configuration and applies the gravity and
Coriolis torques through qfrc_applied (the bench's plant holds the same pose under its gravity
torque). Prints microseconds per step, the median of --repeats:

  mj_step_us          N steps in one mj_step(m, d, nstep=N) call (MuJoCo alone, no Python)
  mj_step_python_us   one mj_step call per step from Python, qfrc_applied set each step

Run with MuJoCo from PyPI in a virtual environment, e.g.

  python3 -m venv /tmp/mujoco-venv && /tmp/mujoco-venv/bin/pip install mujoco
  /tmp/mujoco-venv/bin/python scripts/bench/mujoco_step.py [--json]
"""

import argparse
import json
import os
import statistics
import time

import mujoco
import numpy as np

# The bench's configuration (src/cli/bench_measure.rs).
Q = [0.3, -0.5, 1.2, 0.4, -0.7, 0.2]


def load(urdf):
    model = mujoco.MjModel.from_xml_path(urdf)
    model.opt.timestep = 0.001
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    # MuJoCo reads the URDF's <dynamics friction> as frictionloss, one dry-friction constraint
    # row per joint; the plant's friction is a smoothed torque, not a constraint, so none here
    # (the viscous <dynamics damping> stays, as the plant's).
    model.dof_frictionloss[:] = 0.0
    return model


def hold(model):
    data = mujoco.MjData(model)
    data.qpos[: len(Q)] = Q
    data.qvel[:] = 0.0
    mujoco.mj_forward(model, data)
    # Gravity (and, once moving, Coriolis) torques: what holds the arm still.
    data.qfrc_applied[:] = data.qfrc_bias
    return data


def c_loop_us(model, steps):
    data = hold(model)
    start = time.perf_counter()
    mujoco.mj_step(model, data, nstep=steps)
    return (time.perf_counter() - start) * 1e6 / steps


def python_loop_us(model, steps):
    data = hold(model)
    tau = np.array(data.qfrc_bias)
    start = time.perf_counter()
    for _ in range(steps):
        data.qfrc_applied[:] = tau
        mujoco.mj_step(model, data)
    return (time.perf_counter() - start) * 1e6 / steps


def main():
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--urdf", default=os.path.join(root, "urdf", "tx90.urdf"))
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()

    model = load(args.urdf)
    c_loop_us(model, 1000)  # warm-up
    c_us = statistics.median(c_loop_us(model, args.steps) for _ in range(args.repeats))
    py_us = statistics.median(python_loop_us(model, args.steps) for _ in range(args.repeats))
    report = {
        "mujoco_version": mujoco.__version__,
        "nq": model.nq,
        "nv": model.nv,
        "nefc_at_rest": hold(model).nefc,
        "steps": args.steps,
        "repeats": args.repeats,
        "mj_step_us": c_us,
        "mj_step_python_us": py_us,
    }
    if args.json:
        print(json.dumps(report, indent=2, sort_keys=True))
    else:
        print(f"MuJoCo {report['mujoco_version']}, nq = {model.nq}, median of {args.repeats} x {args.steps} steps")
        print(f"mj_step (nstep loop in C)        {c_us:8.2f} us per step")
        print(f"mj_step (one call per step, Py)  {py_us:8.2f} us per step")


if __name__ == "__main__":
    main()
