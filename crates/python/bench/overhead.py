"""The cost of one Python call of linkwork's dynamics next to Pinocchio's, side by side in one
process: `lw.rnea(model, data, q, v, a)` against `pin.rnea(model, data, q, v, a)` (both include
the Python call, the argument conversion and the result array), and the same for ABA, CRBA and a
frame Jacobian, on the Panda (the 7-DoF arm, and the 9-DoF robot with its fingers) and the UR5.

Rounds alternate between the two libraries; each round times `NUMBER` calls with timeit; the
table gives the median per-call time of each and their ratio. Run by
`cargo xtask bench-compare python` (the release wheel), or directly:
`python bench/overhead.py ROOT [--rounds N]`.
"""

import argparse
import statistics
import sys
import timeit
from pathlib import Path

import numpy as np
import pinocchio as pin

import linkwork as lw

NUMBER = 20_000


def cases(root):
    erd = root / "crates/description/tests/fixtures/erd"
    return [
        ("panda_arm (7 DoF)", root / "crates/dynamics/tests/fixtures/panda_arm.urdf", "panda_link8"),
        ("panda (9 DoF)", erd / "panda_description/urdf/panda.urdf", "panda_link8"),
        ("ur5 (6 DoF)", erd / "ur_description/urdf/ur5_robot.urdf", "tool0"),
    ]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("root", type=Path)
    parser.add_argument("--rounds", type=int, default=15)
    args = parser.parse_args()
    print(f"linkwork {lw.__version__} ({lw._linkwork.__file__}), pinocchio {pin.__version__}")
    print(f"{NUMBER} calls per round, {args.rounds} rounds alternating; medians per call\n")
    print(f"{'robot':<20} {'call':<18} {'linkwork':>10} {'pinocchio':>10} {'ratio':>7}")
    worst = 0.0
    for label, urdf, frame in cases(args.root):
        ours = lw.Model.from_urdf(str(urdf))
        theirs = pin.buildModelFromUrdf(str(urdf))
        d, pd = ours.data(), theirs.createData()
        rng = np.random.default_rng(1)
        q = ours.random_configuration(seed=1)
        v, a = rng.uniform(-1, 1, ours.nv), rng.uniform(-1, 1, ours.nv)
        fid = theirs.getFrameId(frame)
        # Frames by index on both sides (a name costs a lookup on both).
        ours_frame = ours.frame_index(frame)
        calls = [
            ("rnea", lambda: lw.rnea(ours, d, q, v, a), lambda: pin.rnea(theirs, pd, q, v, a)),
            ("aba", lambda: lw.aba(ours, d, q, v, a), lambda: pin.aba(theirs, pd, q, v, a)),
            ("crba", lambda: lw.crba(ours, d, q), lambda: pin.crba(theirs, pd, q)),
            (
                "frame Jacobian",
                lambda: lw.compute_frame_jacobian(ours, d, q, ours_frame, lw.LOCAL_WORLD_ALIGNED),
                lambda: pin.computeFrameJacobian(theirs, pd, q, fid, pin.LOCAL_WORLD_ALIGNED),
            ),
        ]
        for name, mine, reference in calls:
            np.testing.assert_allclose(np.asarray(mine()).shape, np.asarray(reference()).shape)
            times = {"linkwork": [], "pinocchio": []}
            for _ in range(args.rounds):
                times["linkwork"].append(timeit.timeit(mine, number=NUMBER) / NUMBER)
                times["pinocchio"].append(timeit.timeit(reference, number=NUMBER) / NUMBER)
            ours_t = statistics.median(times["linkwork"])
            theirs_t = statistics.median(times["pinocchio"])
            ratio = ours_t / theirs_t
            if name == "rnea":
                worst = max(worst, ratio)
            print(f"{label:<20} {name:<18} {ours_t * 1e9:>8.0f}ns {theirs_t * 1e9:>8.0f}ns {ratio:>7.2f}")
    print(f"\nrnea: the largest linkwork/pinocchio ratio is {worst:.2f} (the target: at most 2)")


if __name__ == "__main__":
    sys.exit(main())
