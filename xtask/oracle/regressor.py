"""Reference joint-torque regressors from Pinocchio (`computeJointTorqueRegressor`) for
linkwork-dynamics' `joint_torque_regressor` and the identification of linkwork-control: per
robot, the body parameters (`Inertia.toDynamicParameters`, in joint order) and, for seeded random
states, Y(q, v, a) and tau = rnea(q, v, a).

Run through `cargo xtask oracle dynamics` (after dynamics.py, which writes the Panda arm);
writes crates/dynamics/tests/fixtures/pinocchio_regressor.json. Units SI; matrices row-major.
"""

import json
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin

ROOT = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[2]
SEED = 20261217
rng = np.random.default_rng(SEED)
ERD = "crates/description/tests/fixtures/erd"
ROBOTS = [
    ("ur5", f"{ERD}/ur_description/urdf/ur5_robot.urdf", False, 3),
    ("panda_arm", "crates/dynamics/tests/fixtures/panda_arm.urdf", False, 3),
    ("puma560", "robots/puma560.urdf", False, 3),
    ("arm2", "robots/arm2.urdf", False, 3),
    ("biped_floating", "robots/biped.urdf", True, 2),
    ("talos_floating", f"{ERD}/talos_data/robots/talos_reduced.urdf", True, 1),
]


def vec(v):
    return [float(x) for x in np.asarray(v).reshape(-1)]


def state(model):
    q = pin.randomConfiguration(model)
    for j in model.joints[1:]:
        if j.shortname() == "JointModelFreeFlyer":
            i = j.idx_q
            q[i:i + 3] = rng.uniform(-1, 1, 3)
            quat = rng.normal(size=4)
            q[i + 3:i + 7] = quat / np.linalg.norm(quat)
        elif j.nq == 1:
            i = j.idx_q
            lo, hi = model.lowerPositionLimit[i], model.upperPositionLimit[i]
            lo = lo if np.isfinite(lo) else -np.pi
            hi = hi if np.isfinite(hi) else np.pi
            q[i] = rng.uniform(lo, hi)
    return q, rng.uniform(-2, 2, model.nv), rng.uniform(-5, 5, model.nv)


def main():
    models = []
    for name, file, floating, count in ROBOTS:
        path = str(ROOT / file)
        model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer()) if floating else pin.buildModelFromUrdf(path)
        data = model.createData()
        params = []
        for i in range(1, model.njoints):
            params += vec(model.inertias[i].toDynamicParameters())
        samples = []
        for _ in range(count):
            q, v, a = state(model)
            y = pin.computeJointTorqueRegressor(model, data, q, v, a)
            samples.append({
                "q": vec(q), "v": vec(v), "a": vec(a),
                "Y": [vec(row) for row in np.asarray(y)],
                "tau": vec(pin.rnea(model, data, q, v, a)),
            })
        models.append({
            "name": name, "file": file, "floating": floating, "nq": model.nq, "nv": model.nv,
            "joints": [model.names[i] for i in range(1, model.njoints)],
            "parameters": params, "samples": samples,
        })
    doc = {
        "generator": f"pinocchio {pin.__version__}, example-robot-data 6.0.0, numpy {np.__version__}, seed {SEED}",
        "conventions": "parameters per joint [m, mc_x, mc_y, mc_z, Ixx, Ixy, Iyy, Ixz, Iyz, Izz] "
        "(inertia about the joint origin, joint frame); Y is nv x 10(njoints-1), row-major",
        "models": models,
    }
    out = ROOT / "crates/dynamics/tests/fixtures/pinocchio_regressor.json"
    out.write_text(json.dumps(doc, indent=None) + "\n")


if __name__ == "__main__":
    main()
