"""The PUMA 560's closed-form IK against the Robotics Toolbox's `ikine_a` (its DH model, all eight
configurations), in the same process; and the numerical solver on targets of the same arm."""

import itertools

import numpy as np
import roboticstoolbox as rtb

import linkwork as lw


def same_configuration(a, b, tol=1e-7):
    """Equal joint angles modulo 2π."""
    d = np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b))))
    return bool(np.all(np.abs(d) < tol))


def test_puma560_analytic_ik_finds_every_rtb_solution():
    puma = rtb.models.DH.Puma560()
    model = lw.Model.builtin("puma560")
    data = model.data()
    ik = lw.AnalyticIk(model)
    assert ik.kind == "spherical wrist"
    rng = np.random.default_rng(560)
    checked = 0
    for _ in range(10):
        q = rng.uniform(puma.qlim[0], puma.qlim[1])
        target = lw.compute_frame_placement(model, data, q, ik.frame)
        ours, flags, within = ik.solve(target)
        assert ours.shape[1] == 6 and len(flags) == len(ours) == len(within)
        # Every solution reaches the target.
        for s in ours:
            reached = lw.compute_frame_placement(model, data, s, ik.frame)
            assert np.abs(reached - target).max() < 1e-9
        # Every RTB solution is one of ours.
        rtb_target = puma.fkine(q)
        # spatialmath's SE3 is accepted as a target as it is (its `.A`).
        assert len(ik.solve(rtb_target)[0]) > 0
        for arm, elbow, wrist in itertools.product("lr", "ud", "nf"):
            sol = puma.ikine_a(rtb_target, config=arm + elbow + wrist)
            if not sol.success:
                continue
            assert any(same_configuration(s, sol.q) for s in ours), (arm + elbow + wrist, sol.q)
            checked += 1
    assert checked >= 40


def test_puma560_numerical_ik_converges_on_rtb_targets():
    model = lw.Model.builtin("puma560")
    data = model.data()
    solver = lw.IkSolver(model, model.nframes - 1)
    rng = np.random.default_rng(7)
    targets = []
    for _ in range(20):
        q = model.random_configuration(seed=int(rng.integers(1 << 30)))
        targets.append(lw.compute_frame_placement(model, data, q, model.nframes - 1))
    qs, converged = solver.solve_many(np.array(targets))
    assert qs.shape == (20, model.nq) and all(converged)
    for q, target in zip(qs, targets):
        assert np.abs(lw.compute_frame_placement(model, data, q, model.nframes - 1) - target).max() < 1e-8
