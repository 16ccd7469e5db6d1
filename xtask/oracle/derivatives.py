"""Reference derivatives for linkwork-dynamics from Pinocchio: for each robot of dynamics.py and
seeded random states, computeRNEADerivatives (without and with external forces),
computeABADerivatives (both), computeGeneralizedGravityDerivatives, the frame velocity and
acceleration derivatives of one frame in the three reference frames, the centre-of-mass velocity
derivative and computeCentroidalDynamicsDerivatives.

Run through `cargo xtask oracle dynamics` (after dynamics.py); writes
crates/dynamics/tests/fixtures/pinocchio_derivatives.json. Derivatives with respect to q are with
respect to the tangent space (q ⊕ δ), as Pinocchio defines them. Matrices row-major; spatial
vectors linear first; external forces in the joints' frames.
"""

import json
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin

sys.path.insert(0, str(Path(__file__).resolve().parent))
import dynamics  # noqa: E402  (the robots and the state sampler of the dynamics fixture)

ROOT = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[2]
SEED = 20261219
dynamics.rng = np.random.default_rng(SEED)
rng = dynamics.rng
mat, vec = dynamics.mat, dynamics.vec

REFERENCES = [("local", pin.ReferenceFrame.LOCAL), ("world", pin.ReferenceFrame.WORLD),
              ("local_world_aligned", pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)]


def frame_of(model):
    """The last body frame (a link, so that linkwork names it the same way)."""
    for i in range(model.nframes - 1, -1, -1):
        if model.frames[i].type == pin.FrameType.BODY and model.frames[i].parentJoint > 0:
            return i
    raise RuntimeError("no body frame")


def sample(model, data, frame):
    s = dynamics.sample_state(model)
    q, v, a, tau = (np.array(s[k]) for k in ("q", "v", "a", "tau_in"))
    fext = [pin.Force.Zero()] + [pin.Force(rng.uniform(-3, 3, 6)) for _ in range(model.njoints - 1)]
    s["fext"] = [vec(f.vector) for f in fext[1:]]

    dq, dv, _ = pin.computeRNEADerivatives(model, data, q, v, a)
    s["dtau_dq"], s["dtau_dv"] = mat(dq), mat(dv)
    s["dtau_da"] = mat(dynamics.sym(data.M))
    dq, dv, _ = pin.computeRNEADerivatives(model, data, q, v, a, fext)
    s["dtau_dq_fext"], s["dtau_dv_fext"] = mat(dq), mat(dv)

    dq, dv, minv = pin.computeABADerivatives(model, data, q, v, tau)
    s["ddq_dq"], s["ddq_dv"], s["ddq_dtau"] = mat(dq), mat(dv), mat(dynamics.sym(minv))
    dq, dv, _ = pin.computeABADerivatives(model, data, q, v, tau, fext)
    s["ddq_dq_fext"], s["ddq_dv_fext"] = mat(dq), mat(dv)

    s["dg_dq"] = mat(pin.computeGeneralizedGravityDerivatives(model, data, q))

    pin.computeForwardKinematicsDerivatives(model, data, q, v, a)
    frames = {}
    for name, ref in REFERENCES:
        dv_dq, dv_dv = pin.getFrameVelocityDerivatives(model, data, frame, ref)
        v_dq, a_dq, a_dv, a_da = pin.getFrameAccelerationDerivatives(model, data, frame, ref)
        frames[name] = {"dv_dq": mat(dv_dq), "dv_dv": mat(dv_dv), "da_dq": mat(a_dq),
                        "da_dv": mat(a_dv), "da_da": mat(a_da)}
    s["frame"] = frames

    pin.centerOfMass(model, data, q, v)
    s["dvcom_dq"] = mat(pin.getCenterOfMassVelocityDerivatives(model, data))

    dh_dq, dhdot_dq, dhdot_dv, dhdot_da = pin.computeCentroidalDynamicsDerivatives(model, data, q, v, a)
    s["dh_dq"], s["dhdot_dq"], s["dhdot_dv"], s["dhdot_da"] = (
        mat(dh_dq), mat(dhdot_dq), mat(dhdot_dv), mat(dhdot_da))
    return s


def main():
    models = []
    for name, path, floating, armature, count in dynamics.loaders():
        if name == "panda_arm_armature":
            count = 2
        count = min(count, 2 if name.startswith("talos") else 3)
        model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer()) if floating else pin.buildModelFromUrdf(str(path))
        if armature is not None:
            model.armature = np.full(model.nv, armature)
        data = model.createData()
        frame = frame_of(model)
        rel = Path(path).resolve().relative_to(ROOT.resolve())
        models.append({
            "name": name,
            "file": str(rel),
            "floating": floating,
            "armature": armature or 0.0,
            "nq": model.nq,
            "nv": model.nv,
            "frame": model.frames[frame].name,
            "samples": [sample(model, data, frame) for _ in range(count)],
        })
    doc = {
        "generator": f"pinocchio {pin.__version__}, example-robot-data 6.0.0, numpy {np.__version__}, seed {SEED}",
        "conventions": "derivatives w.r.t. q in the tangent space (q (+) dq); matrices row-major; "
        "dtau_da and ddq_dtau full symmetric; fext per moving joint in its frame, linear first; "
        "frame derivatives of the named frame; h (centroidal momentum) linear first, about the CoM",
        "models": models,
    }
    (ROOT / "crates/dynamics/tests/fixtures/pinocchio_derivatives.json").write_text(json.dumps(doc) + "\n")


if __name__ == "__main__":
    main()
