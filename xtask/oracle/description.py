"""Reference data for linkwork-description from Pinocchio: how Pinocchio's URDF parser builds a
model from each URDF file (joint order, parents, q/v offsets, placements, merged inertias, frames,
limits) and the world pose of every frame at random configurations.

Run through `cargo xtask oracle description`; writes
  crates/description/tests/fixtures/pinocchio_models.json
Units SI; matrices row-major; spatial inertia as (mass, lever = centre of mass in the joint frame,
rotational inertia about the centre of mass in joint-frame axes).
"""

import json
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin

ROOT = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[2]
SEED = 20261216
rng = np.random.default_rng(SEED)

FIXTURES = ROOT / "crates/description/tests/fixtures"
FILES = [
    ("ur5_robot", FIXTURES / "erd/ur_description/urdf/ur5_robot.urdf", False),
    ("branch_order", FIXTURES / "branch_order.urdf", False),
    ("branch_order_floating", FIXTURES / "branch_order.urdf", True),
]
for urdf in sorted((ROOT / "robots").glob("*.urdf")):
    FILES.append((urdf.stem, urdf, False))
    if urdf.stem == "biped":
        FILES.append(("biped_floating", urdf, True))


def mat(m):
    return [[float(x) for x in row] for row in np.asarray(m)]


def vec(v):
    return [float(x) for x in np.asarray(v).reshape(-1)]


def finite(x):
    return float(x) if np.isfinite(x) else ("inf" if x > 0 else "-inf")


def random_q(model):
    q = np.zeros(model.nq)
    for j in model.joints[1:]:
        s = j.shortname()
        i = j.idx_q
        if s == "JointModelFreeFlyer":
            q[i:i + 3] = rng.uniform(-1, 1, 3)
            quat = rng.normal(size=4)
            q[i + 3:i + 7] = quat / np.linalg.norm(quat)
        elif "RevoluteUnbounded" in s or s.startswith("JointModelRUB"):
            a = rng.uniform(-np.pi, np.pi)
            q[i:i + 2] = [np.cos(a), np.sin(a)]
        elif s == "JointModelPlanar":
            a = rng.uniform(-np.pi, np.pi)
            q[i:i + 4] = [rng.uniform(-1, 1), rng.uniform(-1, 1), np.cos(a), np.sin(a)]
        else:
            lo, hi = model.lowerPositionLimit[i], model.upperPositionLimit[i]
            lo = lo if np.isfinite(lo) else -np.pi
            hi = hi if np.isfinite(hi) else np.pi
            q[i] = rng.uniform(lo, hi)
    return q


def describe(name, path, floating):
    model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer()) if floating else pin.buildModelFromUrdf(str(path))
    data = model.createData()
    joints = []
    for i in range(model.njoints):
        j = model.joints[i]
        inertia = model.inertias[i]
        joints.append({
            "name": model.names[i],
            "type": j.shortname(),
            "parent": int(model.parents[i]),
            "idx_q": int(j.idx_q) if i > 0 else 0,
            "nq": int(j.nq) if i > 0 else 0,
            "idx_v": int(j.idx_v) if i > 0 else 0,
            "nv": int(j.nv) if i > 0 else 0,
            "placement": {"rotation": mat(model.jointPlacements[i].rotation), "translation": vec(model.jointPlacements[i].translation)},
            "inertia": {"mass": float(inertia.mass), "lever": vec(inertia.lever), "inertia": mat(inertia.inertia)},
        })
    frames = [{
        "name": f.name,
        "type": str(f.type).split(".")[-1],
        "parent_joint": int(f.parentJoint),
        "placement": {"rotation": mat(f.placement.rotation), "translation": vec(f.placement.translation)},
    } for f in model.frames]
    samples = []
    for _ in range(5):
        q = random_q(model)
        pin.framesForwardKinematics(model, data, q)
        samples.append({"q": vec(q), "frames": [mat(data.oMf[k].homogeneous) for k in range(len(model.frames))]})
    return {
        "name": name,
        "file": str(path.relative_to(ROOT)),
        "floating": floating,
        "nq": int(model.nq),
        "nv": int(model.nv),
        "joints": joints,
        "frames": frames,
        "lower": [finite(x) for x in model.lowerPositionLimit],
        "upper": [finite(x) for x in model.upperPositionLimit],
        "velocity": [finite(x) for x in model.velocityLimit],
        "effort": [finite(x) for x in model.effortLimit],
        "samples": samples,
    }


def main():
    out = {"generator": f"pinocchio {pin.__version__}, seed {SEED}", "models": [describe(*f) for f in FILES]}
    path = FIXTURES / "pinocchio_models.json"
    path.write_text(json.dumps(out, separators=(",", ":")) + "\n")
    print(f"wrote {path.relative_to(ROOT)} ({len(out['models'])} models)")


if __name__ == "__main__":
    main()
