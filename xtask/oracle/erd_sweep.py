"""The example-robot-data sweep: every URDF (and xacro) file of the example-robot-data wheel, loaded
by Pinocchio with a fixed base and with a free-flyer root.

Run through `cargo xtask oracle description`. It copies the files, unchanged, into
crates/description/tests/fixtures/erd/ (keeping the wheel's `PACKAGE/DIR/FILE` layout, with each
package's README and LICENSE for its licence; meshes are not copied: kinematics and dynamics do
not need them) and writes crates/description/tests/fixtures/erd_pinocchio.json:

  {"generator": …, "files": [{"file": "PACKAGE/DIR/FILE", "package": …, "license": …,
     "fixed": LOAD, "floating": LOAD}], "excluded": [{"file", "license", "why", "fixed", "floating"}]}

where LOAD is {"loads": false, "error": MESSAGE} or {"loads": true, "nq", "nv", "joints": [names in
Pinocchio's order, "universe" first], "inertias": [[mass, cx, cy, cz, Ixx, Ixy, Ixz, Iyy, Iyz,
Izz] per joint]} (the body each joint moves, fixed children merged; centre of mass in the joint
frame, rotational inertia about it in joint-frame axes). Packages whose licence does not allow
redistribution in this repository are measured but not copied (`excluded`).
"""

import importlib.metadata
import json
import re
import shutil
import sys
import sysconfig
from pathlib import Path

import pinocchio as pin

ROOT = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "crates/description/tests/fixtures"
ERD = FIXTURES / "erd"
SHARE = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix/share/example-robot-data"
ROBOTS = SHARE / "robots"

# Licences that forbid what a copy in this MIT/Apache repository would allow.
NOT_REDISTRIBUTABLE = {"CC-BY-NC-ND-4.0": "non-commercial licence: cannot be redistributed with an MIT/Apache project"}


def package_license(package):
    readme = ROBOTS / package / "README.md"
    if readme.is_file():
        m = re.search(r"licen[cs]e:\s*(\S+)", readme.read_text(), re.IGNORECASE)
        if m:
            return m.group(1)
    return "unstated (example-robot-data: BSD-3-Clause)"


def load(path, floating):
    try:
        if floating:
            model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
        else:
            model = pin.buildModelFromUrdf(str(path))
    except Exception as e:  # Pinocchio raises ValueError or RuntimeError
        message = str(e).replace(str(path), Path(path).name)
        return {"loads": False, "error": " ".join(message.split())}
    inertias = []
    for y in model.inertias:
        c, i = y.lever, y.inertia
        inertias.append([float(y.mass), *map(float, c), float(i[0, 0]), float(i[0, 1]), float(i[0, 2]), float(i[1, 1]), float(i[1, 2]), float(i[2, 2])])
    return {
        "loads": True,
        "nq": int(model.nq),
        "nv": int(model.nv),
        "joints": list(model.names),
        "inertias": inertias,
    }


def main():
    files = sorted(p for p in ROBOTS.rglob("*") if p.suffix in (".urdf", ".xacro") and p.is_file())
    if ERD.exists():
        shutil.rmtree(ERD)
    ERD.mkdir(parents=True)
    out, excluded, packages = [], [], set()
    for path in files:
        rel = path.relative_to(ROBOTS).as_posix()
        package = rel.split("/")[0]
        license = package_license(package)
        entry = {"file": rel, "package": package, "license": license, "fixed": load(path, False), "floating": load(path, True)}
        if license in NOT_REDISTRIBUTABLE:
            excluded.append({**entry, "why": NOT_REDISTRIBUTABLE[license]})
            continue
        target = ERD / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(path, target)
        packages.add(package)
        out.append(entry)
    for package in sorted(packages):
        for name in ("README.md", "LICENSE"):
            source = ROBOTS / package / name
            if source.is_file():
                shutil.copyfile(source, ERD / package / name)
    wheel_license = next(Path(sysconfig.get_paths()["purelib"]).glob("example_robot_data-*.dist-info/licenses/LICENSE"))
    shutil.copyfile(wheel_license, ERD / "LICENSE")
    doc = {
        "generator": f"pinocchio {pin.__version__}, example-robot-data {importlib.metadata.version('example-robot-data')}",
        "files": out,
        "excluded": excluded,
    }
    target = FIXTURES / "erd_pinocchio.json"
    target.write_text(json.dumps(doc, separators=(",", ":")) + "\n")
    loads = sum(e["fixed"]["loads"] for e in out)
    print(f"wrote {target.relative_to(ROOT)}: {len(out)} files copied ({loads} load in Pinocchio), {len(excluded)} measured but not copied")


if __name__ == "__main__":
    main()
