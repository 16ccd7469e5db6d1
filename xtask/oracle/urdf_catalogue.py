"""What Pinocchio makes of each case of the URDF catalogue
(crates/description/tests/fixtures/urdf_catalogue.toml): whether it loads the file, and if so nq,
nv, the joint order, the merged body masses, the joint placements' translations and the position
limits. linkwork's decision for each case (error, warning or clean) is checked against these in
crates/description/tests/catalogue.rs, and the README's decision table lists both.

Run through `cargo xtask oracle description`; writes
crates/description/tests/fixtures/urdf_catalogue_pinocchio.json.
"""

import json
import sys
import tempfile
import tomllib
from pathlib import Path

import numpy as np
import pinocchio as pin

ROOT = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "crates/description/tests/fixtures"

# The catalogue's two abbreviations, expanded exactly as tests/catalogue.rs does.
INERTIAL = '<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>'
LIMIT = '<limit lower="-1" upper="1" effort="10" velocity="2"/>'


def finite(x):
    return float(x) if np.isfinite(x) else ("inf" if x > 0 else "-inf")


def measure(path):
    try:
        model = pin.buildModelFromUrdf(str(path))
    except Exception as e:  # ValueError or RuntimeError
        return {"loads": False, "error": " ".join(str(e).replace(str(path), path.name).split())}
    return {
        "loads": True,
        "nq": int(model.nq),
        "nv": int(model.nv),
        "joints": list(model.names),
        "masses": [float(y.mass) for y in model.inertias],
        "translations": [[float(x) for x in p.translation] for p in model.jointPlacements],
        "lower": [finite(x) for x in model.lowerPositionLimit],
        "upper": [finite(x) for x in model.upperPositionLimit],
    }


def main():
    catalogue = tomllib.loads((FIXTURES / "urdf_catalogue.toml").read_text())
    cases = {}
    with tempfile.TemporaryDirectory() as tmp:
        for case in catalogue["case"]:
            path = Path(tmp) / case.get("source", "r.urdf")
            path.write_text(case["urdf"].replace("@I@", INERTIAL).replace("@L@", LIMIT))
            cases[case["name"]] = measure(path)
            path.unlink()
    out = {"generator": f"pinocchio {pin.__version__}", "cases": cases}
    target = FIXTURES / "urdf_catalogue_pinocchio.json"
    target.write_text(json.dumps(out, indent=1) + "\n")
    loads = sum(c["loads"] for c in cases.values())
    print(f"wrote {target.relative_to(ROOT)}: {len(cases)} cases, {loads} load in Pinocchio")


if __name__ == "__main__":
    main()
