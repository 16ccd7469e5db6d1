"""A wheel of the Python bindings from an extension that cargo has already built (CI's dev
build): the package files of crates/python/python/linkwork plus the extension as
linkwork/_linkwork.abi3.so, with the .dist-info (METADATA, WHEEL, RECORD) a wheel needs.

maturin makes the real wheels (`pip install ./crates/python`, `cargo xtask python`); CI uses
this to install the extension it compiled within the workspace's test build, so that the
dependency tree is not compiled a second time with other features.

    python dev_wheel.py ROOT EXTENSION OUT_DIR
"""

import base64
import hashlib
import re
import sys
import sysconfig
import zipfile
from pathlib import Path


def version(root):
    text = (root / "crates/python/pyproject.toml").read_text()
    return re.search(r'^version = "([^"]+)"', text, re.M).group(1)


def record_line(name, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}"


def main():
    root, extension, out = Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3])
    v = version(root)
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    tag = f"cp39-abi3-{platform}"
    files = {}
    package = root / "crates/python/python/linkwork"
    for path in sorted(package.rglob("*")):
        if path.is_file() and "__pycache__" not in path.parts:
            files[f"linkwork/{path.relative_to(package).as_posix()}"] = path.read_bytes()
    files["linkwork/_linkwork.abi3.so"] = extension.read_bytes()
    info = f"linkwork-{v}.dist-info"
    files[f"{info}/METADATA"] = (
        "Metadata-Version: 2.1\nName: linkwork\n"
        f"Version: {v}\nRequires-Python: >=3.9\nRequires-Dist: numpy>=1.22\n"
    ).encode()
    files[f"{info}/WHEEL"] = (
        f"Wheel-Version: 1.0\nGenerator: linkwork xtask\nRoot-Is-Purelib: false\nTag: {tag}\n"
    ).encode()
    record = [record_line(name, data) for name, data in files.items()] + [f"{info}/RECORD,,"]
    files[f"{info}/RECORD"] = ("\n".join(record) + "\n").encode()
    out.mkdir(parents=True, exist_ok=True)
    wheel = out / f"linkwork-{v}-{tag}.whl"
    with zipfile.ZipFile(wheel, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in files.items():
            z.writestr(name, data)
    print(wheel)


if __name__ == "__main__":
    main()
