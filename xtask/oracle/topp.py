"""Reference data for linkwork-trajectory's time-optimal path parameterisation from TOPP-RA (the
`toppra` Python package, its Cython "seidel" stage solver): seeded random 7-DoF paths — cubic
splines through 8 waypoints with zero end derivatives (scipy's `CubicSpline(bc_type="clamped")`,
the same curve as linkwork's `CubicSpline` with `WaypointVelocities::ContinuousAcceleration` at
rest) — under per-joint velocity and acceleration limits, and Panda paths (example-robot-data's
arm, the dynamics fixtures' URDF) with joint torque limits through Pinocchio's RNEA.

For each path: TOPP-RA's duration at 100, 1000 and 5000 gridpoints (rest to rest), how far its
1000-gridpoint output exceeds the limits between gridpoints (dense re-sampling), and the path's
position and derivatives at a few parameters, so the Rust test can check that it builds the same
curve.

Run through `cargo xtask oracle trajectory`; writes crates/trajectory/tests/fixtures/toppra.json.
Units SI (rad, s, N·m); `s` is the spline parameter.
"""

import logging
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import toppra as ta
import toppra.algorithm as algo
import toppra.constraint as constraint

import fixture

ROOT = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[2]
SEED = 20261216
rng = np.random.default_rng(SEED)
DOFS = 7
WAYPOINTS = 8
PANDA = ROOT / "crates/dynamics/tests/fixtures/panda_arm.urdf"
logging.disable(logging.CRITICAL)


def knots():
    steps = rng.uniform(0.5, 1.5, WAYPOINTS - 1)
    return np.concatenate([[0.0], np.cumsum(steps)])


def solve(path, constraints, gridpoints):
    instance = algo.TOPPRA(
        constraints,
        path,
        gridpoints=np.linspace(0.0, path.duration, gridpoints),
        parametrizer="ParametrizeConstAccel",
    )
    return instance.compute_trajectory(0.0, 0.0)


def overshoot(trajectory, vmax, amax, torque=None):
    """The largest relative excess max|q̇|/v − 1, max|q̈|/a − 1 (and torque) on 20001 samples."""
    ts = np.linspace(0.0, trajectory.duration, 20001)
    qd, qdd = trajectory(ts, 1), trajectory(ts, 2)
    out = {
        "velocity": float(np.max(np.abs(qd) / vmax) - 1.0),
        "acceleration": float(np.max(np.abs(qdd) / amax) - 1.0),
    }
    if torque is not None:
        inv_dyn, tmax = torque
        q = trajectory(ts)
        tau = np.array([inv_dyn(q[i], qd[i], qdd[i]) for i in range(len(ts))])
        out["torque"] = float(np.max(np.abs(tau) / tmax) - 1.0)
    return out


def case(kind):
    ss = knots()
    as_list = lambda x: [float(v) for v in np.ravel(x)]
    if kind == "box":
        wp = rng.uniform(-1.5, 1.5, (WAYPOINTS, DOFS))
        vmax = rng.uniform(0.5, 2.5, DOFS)
        amax = rng.uniform(1.0, 6.0, DOFS)
        torque = None
    else:
        model = pin.buildModelFromUrdf(str(PANDA))
        data = model.createData()
        lower, upper = model.lowerPositionLimit, model.upperPositionLimit
        mid, half = 0.5 * (lower + upper), 0.5 * (upper - lower)
        wp = mid + rng.uniform(-0.6, 0.6, (WAYPOINTS, DOFS)) * half
        vmax = model.velocityLimit.copy()
        amax = np.full(DOFS, 12.0)
        # Half the rated torques, so the torque limits bind on most of the path.
        tmax = 0.5 * model.effortLimit.copy()

        def inv_dyn(q, qd, qdd):
            return pin.rnea(model, data, q, qd, qdd).copy()

        torque = (inv_dyn, tmax)
    path = ta.SplineInterpolator(ss, wp, bc_type="clamped")
    constraints = [
        constraint.JointVelocityConstraint(np.vstack([-vmax, vmax]).T),
        constraint.JointAccelerationConstraint(np.vstack([-amax, amax]).T),
    ]
    if torque is not None:
        constraints.append(
            constraint.JointTorqueConstraint(torque[0], np.vstack([-torque[1], torque[1]]).T, np.zeros(DOFS))
        )
    durations = {}
    for n in (100, 1000, 5000):
        traj = solve(path, constraints, n)
        if traj is None:
            return None
        durations[str(n)] = float(traj.duration)
        if n == 1000:
            over = overshoot(traj, vmax, amax, torque)
    probe = np.linspace(0.0, ss[-1], 9)
    out = {
        "kind": kind,
        "knots": as_list(ss),
        "waypoints": [as_list(w) for w in wp],
        "max_velocity": as_list(vmax),
        "max_acceleration": as_list(amax),
        "toppra_duration": durations,
        "toppra_overshoot_1000": over,
        "probe": {
            "s": as_list(probe),
            "position": [as_list(path(s)) for s in probe],
            "first": [as_list(path(s, 1)) for s in probe],
            "second": [as_list(path(s, 2)) for s in probe],
        },
    }
    if torque is not None:
        out["robot"] = "crates/dynamics/tests/fixtures/panda_arm.urdf"
        out["max_torque"] = as_list(torque[1])
    return out


def main():
    cases = []
    for kind, count in [("box", 12), ("panda_torque", 4)]:
        made = 0
        while made < count:
            c = case(kind)
            if c is not None:
                cases.append(c)
                made += 1
    out = ROOT / "crates/trajectory/tests/fixtures/toppra.json"
    from importlib.metadata import version

    fixture.write(
        out,
        "xtask/oracle/topp.py",
        f"toppra {version('toppra')} (ParametrizeConstAccel, default seidel solver), "
        f"pinocchio {version('pin')}",
        SEED,
        DOFS,
        cases,
    )

if __name__ == "__main__":
    main()
