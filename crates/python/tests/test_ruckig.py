"""Jerk-limited durations against Ruckig's Python package (its C++ core), in the same process."""

import numpy as np
from ruckig import InputParameter, Result, Ruckig, RuckigError, Trajectory

import linkwork as lw

DOFS = 7


def ruckig_duration(p0, v0, a0, p1, v1, a1, vmax, amax, jmax):
    inp = InputParameter(DOFS)
    inp.current_position, inp.current_velocity, inp.current_acceleration = p0, v0, a0
    inp.target_position, inp.target_velocity, inp.target_acceleration = p1, v1, a1
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = vmax, amax, jmax
    traj = Trajectory(DOFS)
    try:
        result = Ruckig(DOFS).calculate(inp, traj)
    except RuckigError:
        return None
    if result not in (Result.Working, Result.Finished):
        return None
    return traj.duration


def test_jerk_limited_durations_match_ruckig():
    rng = np.random.default_rng(20261218)
    compared = 0
    for case in range(80):
        vmax = rng.uniform(0.5, 3.0, DOFS)
        amax = rng.uniform(0.5, 6.0, DOFS)
        jmax = rng.uniform(2.0, 40.0, DOFS)
        p0, p1 = rng.uniform(-3.0, 3.0, DOFS), rng.uniform(-3.0, 3.0, DOFS)
        if case < 20:
            v0 = a0 = v1 = a1 = np.zeros(DOFS)
        else:
            v0 = rng.uniform(-1.0, 1.0, DOFS) * vmax
            a0 = rng.uniform(-1.0, 1.0, DOFS) * amax
            v1 = rng.uniform(-0.8, 0.8, DOFS) * vmax
            a1 = rng.uniform(-0.5, 0.5, DOFS) * amax
            if np.any(np.abs(v0 + a0 * np.abs(a0) / (2 * jmax)) > vmax):
                continue
        theirs = ruckig_duration(p0, v0, a0, p1, v1, a1, vmax, amax, jmax)
        if theirs is None:
            continue
        ours = lw.Trajectory.jerk_limited(p0, p1, vmax, amax, jmax, v0=v0, a0=a0, v1=v1, a1=a1)
        assert np.isfinite(ours.duration)
        assert abs(ours.duration - theirs) <= 1e-9 * max(1.0, theirs), (case, ours.duration, theirs)
        # The motion ends at the target state and keeps the limits on a dense grid.
        p, v, a = ours.sample(ours.duration)
        assert np.abs(p - p1).max() < 1e-9 and np.abs(v - v1).max() < 1e-9
        ps, vs, accs = ours.sample_many(np.linspace(0.0, ours.duration, 400))
        assert ps.shape == (400, DOFS)
        assert (np.abs(accs) <= amax * (1 + 1e-9) + 1e-12).all()
        compared += 1
    assert compared >= 50
