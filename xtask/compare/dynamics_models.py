"""Writes the robots of crates/dynamics/benches/inputs.json as Pinocchio text archives for the
C++ side of `cargo xtask bench-compare dynamics` (which reads models without Pinocchio's URDF
parser library), and their states as plain text (`nq nv count`, then q, v, a, tau per state).

Usage: python dynamics_models.py ROOT OUT_DIR
"""

import json
import sys
from pathlib import Path

import pinocchio as pin

root, out = Path(sys.argv[1]), Path(sys.argv[2])
out.mkdir(parents=True, exist_ok=True)
doc = json.loads((root / "crates/dynamics/benches/inputs.json").read_text())
for name, robot in doc["robots"].items():
    path = str(root / robot["file"])
    model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer()) if robot["floating"] else pin.buildModelFromUrdf(path)
    if (model.nq, model.nv) != (robot["nq"], robot["nv"]):
        sys.exit(f"{name}: Pinocchio builds nq = {model.nq}, nv = {model.nv}, inputs.json says {robot['nq']}, {robot['nv']}")
    model.saveToText(str(out / f"{name}.model.txt"))
    lines = [f"{model.nq} {model.nv} {len(robot['states'])}"]
    for s in robot["states"]:
        for key in ("q", "v", "a", "tau_in"):
            lines.append(" ".join(repr(float(x)) for x in s[key]))
    (out / f"{name}.states.txt").write_text("\n".join(lines) + "\n")
    print(f"{name}: {out / (name + '.model.txt')}")
