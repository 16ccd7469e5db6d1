"""Times MuJoCo on the simulation linkwork's sim benchmarks time, for
`cargo xtask bench-compare sim`.

The Panda arm of the dynamics benchmarks (crates/dynamics/tests/fixtures/panda_arm.urdf, Franka's
inertial parameters; its visual and collision meshes dropped, as the contact-free comparison needs
none), compiled by MuJoCo's own URDF importer, stepped at 1 ms with MuJoCo's semi-implicit Euler
integrator, contacts disabled, a constant generalised force applied (`qfrc_applied`, as linkwork's
benchmark commands constant efforts). Prints `<criterion id>/mujoco <median ns>` per line:

- `sim/step/panda/dynamics/mujoco` and `sim/step/panda/rapier/mujoco`: ns per `mj_step`, the
  median over rounds of `mj_step(model, data, nstep=N)` / N (the loop in C: no Python per step).

Usage: mujoco_timer.py ROOT
"""

import re
import statistics
import sys
import time
from pathlib import Path

import mujoco
import numpy as np

ROOT = Path(sys.argv[1])
URDF = ROOT / "crates/dynamics/tests/fixtures/panda_arm.urdf"


def panda():
    text = URDF.read_text()
    text = re.sub(r"<visual>.*?</visual>", "", text, flags=re.S)
    text = re.sub(r"<collision>.*?</collision>", "", text, flags=re.S)
    model = mujoco.MjModel.from_xml_string(text)
    model.opt.timestep = 1e-3
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    return model


def main():
    model = panda()
    data = mujoco.MjData(model)
    assert model.nv == 7, model.nv
    q0 = np.array([0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8])
    data.qpos[:] = q0
    data.qfrc_applied[:] = 0.1 * np.arange(model.nv)
    steps, rounds = 20_000, 9
    mujoco.mj_step(model, data, nstep=steps)
    per_step = []
    for _ in range(rounds):
        data.qpos[:] = q0
        data.qvel[:] = 0.0
        start = time.perf_counter_ns()
        mujoco.mj_step(model, data, nstep=steps)
        per_step.append((time.perf_counter_ns() - start) / steps)
    assert np.all(np.isfinite(data.qpos)), data.qpos
    ns = statistics.median(per_step)
    for id_ in ("sim/step/panda/dynamics", "sim/step/panda/rapier"):
        print(f"{id_}/mujoco {ns:.1f}")


main()
