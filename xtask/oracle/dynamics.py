"""Reference data for linkwork-dynamics from Pinocchio: for each robot and seeded random states,
RNEA, ABA, CRBA, M⁻¹, generalised gravity, nonlinear effects, the Coriolis matrix, centre of mass
(position, velocity, acceleration, Jacobian), energies and the centroidal momentum (matrix).

Run through `cargo xtask oracle dynamics`; writes crates/dynamics/tests/fixtures/pinocchio_dynamics.json
from the example-robot-data 6.0.0 URDFs that `erd_sweep.py` keeps in
crates/description/tests/fixtures/erd/ (the one copy), plus crates/dynamics/tests/fixtures/panda_arm.urdf,
derived from the Panda's (Apache-2.0, its licence beside the original).
Units SI; matrices row-major; spatial vectors linear first.
"""

import json
import re
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin

ROOT = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[2]
SEED = 20261218
rng = np.random.default_rng(SEED)
FIXTURES = ROOT / "crates/dynamics/tests/fixtures"
# The example-robot-data files, kept once by the description crate's fixtures (erd_sweep.py).
ERD = "crates/description/tests/fixtures/erd"
UR5 = f"{ERD}/ur_description/urdf/ur5_robot.urdf"
PANDA = f"{ERD}/panda_description/urdf/panda.urdf"
TALOS = f"{ERD}/talos_data/robots/talos_reduced.urdf"
PANDA_ARM = "crates/dynamics/tests/fixtures/panda_arm.urdf"


def erd_robots():
    """The example-robot-data URDFs used here, and the Panda arm derived from the Panda."""
    panda = (ROOT / PANDA).read_text()
    # The 7-DoF arm: the two finger joints made fixed at zero opening, which is what Pinocchio's
    # buildReducedModel gives when the fingers are locked at q = 0.
    arm = re.sub(r'(<joint name="panda_finger_joint[12]" type=")prismatic(")', r"\1fixed\2", panda)
    arm = re.sub(r"\s*<mimic joint=\"panda_finger_joint1\"/>", "", arm)
    (ROOT / PANDA_ARM).write_text(arm)
    return ROOT / PANDA_ARM, ROOT / PANDA, ROOT / TALOS, ROOT / UR5


def loaders():
    """(name, urdf path, floating, armature or None, samples)."""
    panda_arm, panda, talos, ur5 = erd_robots()
    return [
        ("ur5", ur5, False, None, 10),
        ("panda_arm", panda_arm, False, None, 10),
        ("panda_arm_armature", panda_arm, False, 0.1, 4),
        ("panda", panda, False, None, 6),
        ("talos", talos, False, None, 3),
        ("talos_floating", talos, True, None, 3),
        ("puma560", ROOT / "robots/puma560.urdf", False, None, 10),
        ("biped_floating", ROOT / "robots/biped.urdf", True, None, 6),
        ("two_link", ROOT / "robots/two_link.urdf", False, None, 6),
        ("planar3r", ROOT / "robots/planar3r.urdf", False, None, 4),
    ]


def mat(m):
    return [[float(x) for x in row] for row in np.asarray(m)]


def vec(v):
    return [float(x) for x in np.asarray(v).reshape(-1)]


def sym(m):
    m = np.asarray(m)
    return np.triu(m) + np.triu(m, 1).T


def sample_state(model):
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
    v = rng.uniform(-2, 2, model.nv)
    a = rng.uniform(-5, 5, model.nv)
    tau_in = rng.uniform(-10, 10, model.nv)
    return {"q": vec(q), "v": vec(v), "a": vec(a), "tau_in": vec(tau_in)}


def sample(model, data):
    out = sample_state(model)
    q, v, a, tau_in = (np.array(out[k]) for k in ("q", "v", "a", "tau_in"))
    out["tau"] = vec(pin.rnea(model, data, q, v, a))
    out["ddq"] = vec(pin.aba(model, data, q, v, tau_in))
    out["M"] = mat(sym(pin.crba(model, data, q)))
    out["Minv"] = mat(sym(pin.computeMinverse(model, data, q)))
    out["g"] = vec(pin.computeGeneralizedGravity(model, data, q))
    out["nle"] = vec(pin.nonLinearEffects(model, data, q, v))
    out["C"] = mat(pin.computeCoriolisMatrix(model, data, q, v))
    pin.centerOfMass(model, data, q, v, a)
    out["com"], out["vcom"], out["acom"] = vec(data.com[0]), vec(data.vcom[0]), vec(data.acom[0])
    out["Jcom"] = mat(pin.jacobianCenterOfMass(model, data, q))
    out["kinetic_energy"] = float(pin.computeKineticEnergy(model, data, q, v))
    out["potential_energy"] = float(pin.computePotentialEnergy(model, data, q))
    pin.ccrba(model, data, q, v)
    out["Ag"] = mat(data.Ag)
    out["hg"] = vec(data.hg.vector)
    return out


def main():
    models = []
    for name, path, floating, armature, count in loaders():
        model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer()) if floating else pin.buildModelFromUrdf(str(path))
        if armature is not None:
            model.armature = np.full(model.nv, armature)
        data = model.createData()
        rel = Path(path).resolve().relative_to(ROOT.resolve())
        models.append({
            "name": name,
            "file": str(rel),
            "floating": floating,
            "armature": armature or 0.0,
            "nq": model.nq,
            "nv": model.nv,
            "joints": [model.names[i] for i in range(1, model.njoints)],
            "samples": [sample(model, data) for _ in range(count)],
        })
    doc = {
        "generator": f"pinocchio {pin.__version__}, example-robot-data 6.0.0, numpy {np.__version__}, seed {SEED}",
        "conventions": "M and Minv full symmetric; C is Pinocchio's computeCoriolisMatrix (Mdot - 2C skew); "
        "acom without gravity; Ag, hg centroidal (about the CoM, world axes, linear first); "
        "potential energy -sum m_i g.c_i of the moving bodies",
        "models": models,
    }
    (FIXTURES / "pinocchio_dynamics.json").write_text(json.dumps(doc, indent=None) + "\n")
    write_bench_inputs()


def write_bench_inputs():
    """The robots and random states of the dynamics benchmarks (criterion and bench-compare read
    the same file): 16 states each, q within the limits, v ~ U[-2, 2], a ~ U[-5, 5],
    tau ~ U[-10, 10]."""
    robots = [
        ("ur5", UR5, False),
        ("panda7", PANDA_ARM, False),
        ("panda9", PANDA, False),
        ("talos", TALOS, False),
        ("talos_ff", TALOS, True),
    ]
    out = {}
    for name, file, floating in robots:
        path = str(ROOT / file)
        model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer()) if floating else pin.buildModelFromUrdf(path)
        data = model.createData()
        states = []
        for _ in range(16):
            s = sample_state(model)
            states.append({k: s[k] for k in ("q", "v", "a", "tau_in")})
        out[name] = {"file": file, "floating": floating, "nq": model.nq, "nv": model.nv, "states": states}
    doc = {"generator": f"pinocchio {pin.__version__}, seed {SEED}", "robots": out}
    (ROOT / "crates/dynamics/benches/inputs.json").write_text(json.dumps(doc, indent=1) + "\n")


if __name__ == "__main__":
    main()
