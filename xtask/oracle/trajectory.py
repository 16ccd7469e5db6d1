"""Reference data for linkwork-trajectory from Ruckig (the `ruckig` Python package, Ruckig's
C++ core): seeded random 7-DoF state-to-state problems — start and target position, velocity
and acceleration, per-joint velocity, acceleration and jerk limits — with Ruckig's
time-synchronised duration, and rest-to-rest problems (the seven-phase S-curves).

Run through `cargo xtask oracle trajectory`; writes crates/trajectory/tests/fixtures/ruckig.json.
Units SI (rad, s).
"""

import sys
from pathlib import Path

import numpy as np
from ruckig import InputParameter, Result, Ruckig, RuckigError, Trajectory

import fixture

ROOT = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[2]
SEED = 20261215
rng = np.random.default_rng(SEED)
DOFS = 7


def case(rest):
    vmax = rng.uniform(0.5, 3.0, DOFS)
    amax = rng.uniform(0.5, 6.0, DOFS)
    jmax = rng.uniform(2.0, 40.0, DOFS)
    p0 = rng.uniform(-3.0, 3.0, DOFS)
    p1 = rng.uniform(-3.0, 3.0, DOFS)
    if rest:
        v0 = a0 = v1 = a1 = np.zeros(DOFS)
    else:
        # Within the limits so that no braking phase is needed at the target.
        v0 = rng.uniform(-1.0, 1.0, DOFS) * vmax
        a0 = rng.uniform(-1.0, 1.0, DOFS) * amax
        v1 = rng.uniform(-0.8, 0.8, DOFS) * vmax
        a1 = rng.uniform(-0.5, 0.5, DOFS) * amax
    # A start whose acceleration carries the velocity past its limit before the jerk can stop it
    # (v0 + a0|a0|/2j beyond vmax) forces Ruckig to overshoot in a braking phase; keep the
    # problems where every limit can hold.
    if np.any(np.abs(v0 + a0 * np.abs(a0) / (2 * jmax)) > vmax):
        return None
    inp = InputParameter(DOFS)
    inp.current_position, inp.current_velocity, inp.current_acceleration = p0, v0, a0
    inp.target_position, inp.target_velocity, inp.target_acceleration = p1, v1, a1
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = vmax, amax, jmax
    traj = Trajectory(DOFS)
    try:
        result = Ruckig(DOFS).calculate(inp, traj)
    except RuckigError:
        # A target state that must overshoot its limits: not a case to compare durations on.
        return None
    if result not in (Result.Working, Result.Finished):
        return None
    as_list = lambda x: [float(v) for v in x]
    return {
        "start": {"position": as_list(p0), "velocity": as_list(v0), "acceleration": as_list(a0)},
        "target": {"position": as_list(p1), "velocity": as_list(v1), "acceleration": as_list(a1)},
        "limits": {"velocity": as_list(vmax), "acceleration": as_list(amax), "jerk": as_list(jmax)},
        "duration": float(traj.duration),
    }


def main():
    cases = []
    for rest, count in [(True, 60), (False, 240)]:
        made = 0
        while made < count:
            c = case(rest)
            if c is not None:
                c["rest_to_rest"] = rest
                cases.append(c)
                made += 1
    out = ROOT / "crates/trajectory/tests/fixtures/ruckig.json"
    import ruckig

    fixture.write(
        out,
        "xtask/oracle/trajectory.py",
        f"ruckig {getattr(ruckig, '__version__', '0.19.4')} (Python package)",
        SEED,
        DOFS,
        cases,
    )

if __name__ == "__main__":
    main()
