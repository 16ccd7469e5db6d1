"""Shared fixtures of the linkwork Python tests: the repository's robot files and a NaN-aware
comparison that also counts what it compared."""

from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[3]
ERD = ROOT / "crates/description/tests/fixtures/erd"
ROBOTS = {
    # name: (URDF path, free-flyer root)
    "ur5": (ERD / "ur_description/urdf/ur5_robot.urdf", False),
    "panda_arm": (ROOT / "crates/dynamics/tests/fixtures/panda_arm.urdf", False),
    "panda": (ERD / "panda_description/urdf/panda.urdf", False),
    "talos": (ERD / "talos_data/robots/talos_reduced.urdf", False),
    "talos_floating": (ERD / "talos_data/robots/talos_reduced.urdf", True),
    "puma560": (ROOT / "robots/puma560.urdf", False),
    "biped_floating": (ROOT / "robots/biped.urdf", True),
}


class Compared:
    """Counts the entries compared, so that a test can assert that it compared something."""

    def __init__(self):
        self.entries = 0

    def close(self, ours, theirs, what, tol=1e-9):
        ours = np.asarray(ours, dtype=float)
        theirs = np.asarray(theirs, dtype=float)
        assert ours.shape == theirs.shape, f"{what}: shape {ours.shape} vs {theirs.shape}"
        assert ours.size > 0, f"{what}: nothing to compare"
        # NaN-aware: a NaN on either side fails, it is never "equal".
        assert np.isfinite(ours).all(), f"{what}: linkwork gave a non-finite value"
        assert np.isfinite(theirs).all(), f"{what}: the reference gave a non-finite value"
        scale = max(1.0, float(np.abs(theirs).max()))
        err = float(np.abs(ours - theirs).max())
        assert err <= tol * scale, f"{what}: max error {err:.3e} > {tol:.0e} x {scale:.3g}"
        self.entries += ours.size


@pytest.fixture
def compared():
    return Compared()
