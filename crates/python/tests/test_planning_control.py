"""Planning (native checkers and a Python callable) and control loops on simulated hardware."""

import numpy as np
import pytest

import linkwork as lw


def test_rrt_connect_in_a_box_world_finds_a_valid_path():
    world = lw.BoxWorld(2, [([0.4, -1.0], [0.6, 0.8])])
    assert world.is_valid([0.0, 0.0]) and not world.is_valid([0.5, 0.0])
    lo, hi = [-1.0, -1.0], [1.0, 1.0]
    result = lw.plan([0.0, 0.0], [0.9, 0.0], world, lo, hi, seed=3)
    assert result.solved and result.path.shape[1] == 2 and result.path.shape[0] >= 3
    np.testing.assert_array_equal(result.path[0], [0.0, 0.0])
    np.testing.assert_array_equal(result.path[-1], [0.9, 0.0])
    assert lw.path_valid(result.path, world, lo, hi)
    # Positive control: the straight line goes through the box.
    assert not lw.path_valid(np.array([[0.0, 0.0], [0.9, 0.0]]), world, lo, hi)
    # The exact shortest path of the visibility graph passes over the box's two upper corners.
    exact = lw.plan([0.0, 0.0], [0.9, 0.0], world, lo, hi, planner="visibility")
    corner = np.hypot(0.4, 0.8) + 0.2 + np.hypot(0.3, 0.8)
    assert exact.solved and abs(exact.length - corner) < 1e-6
    assert result.length >= exact.length - 1e-9


def test_a_python_callable_is_a_validity_and_its_exception_comes_through():
    calls = []

    def free(q):
        calls.append(1)
        return np.hypot(q[0] - 0.5, q[1]) > 0.3

    result = lw.plan([0.0, 0.0], [1.0, 0.0], free, [-1.0, -1.0], [2.0, 1.0], planner="rrt-connect", seed=1)
    assert result.solved and len(calls) > 10
    assert all(np.hypot(p[0] - 0.5, p[1]) > 0.3 for p in result.path)

    def broken(q):
        raise RuntimeError("the checker broke")

    with pytest.raises(RuntimeError, match="the checker broke"):
        lw.plan([0.0, 0.0], [1.0, 0.0], broken, [-1.0, -1.0], [2.0, 1.0])
    with pytest.raises(lw.PlanningError):
        lw.plan([0.5, 0.0], [1.0, 0.0], free, [-1.0, -1.0], [2.0, 1.0])  # start in collision
    with pytest.raises(lw.PlanningError, match="unknown planner"):
        lw.plan([0.0, 0.0], [1.0, 0.0], free, [-1.0, -1.0], [2.0, 1.0], planner="astar")


def test_the_puma_plans_around_a_box_with_the_native_checker():
    puma = lw.Model.builtin("puma560")
    world = lw.RobotWorld(puma, [("pillar", [0.2, 0.2, 1.0], [0.6, 0.0, 0.5])])
    assert world.dimension == 6
    start = np.array([-0.8, -0.3, 0.2, 0.0, 0.3, 0.0])
    goal = np.array([0.8, -0.3, 0.2, 0.0, 0.3, 0.0])
    assert world.is_valid(start) and world.is_valid(goal)
    result = lw.plan(start, goal, world, seed=2, time_limit=20.0)
    assert result.solved, result
    assert lw.path_valid(result.path, world)


def test_computed_torque_tracks_better_than_pd_on_the_dynamics_plant():
    arm = lw.Model.builtin("arm2")
    reference = lw.Trajectory.quintic([0.0, 0.0], [1.0, -0.5], duration=1.0)
    ct = lw.track(arm, reference, controller="computed_torque", rate=1000.0)
    pd = lw.track(arm, reference, controller="pd", rate=1000.0)
    assert ct.position.shape == (1001, 2) and ct.joints == arm.joint_names[1:]
    assert ct.rms_error().max() < 1e-3
    assert pd.rms_error().max() > 10 * ct.rms_error().max()
    np.testing.assert_allclose(ct.position[-1], [1.0, -0.5], atol=1e-3)
    # A heavier plant than the model: a model error the controller does not know.
    heavy = lw.track(arm, reference, plant=lw.Model.builtin("arm2").with_armature([0.5, 0.5]))
    assert heavy.rms_error().max() > ct.rms_error().max()


def test_the_same_controller_runs_on_rapier():
    arm = lw.Model.builtin("arm2")
    reference = lw.Trajectory.quintic([0.0, 0.0], [0.5, 0.5], duration=1.0)
    run = lw.track(arm, reference, backend="rapier", rate=500.0)
    assert run.backend == "rapier" and run.rms_error().max() < 0.05


def test_a_python_controller_holds_the_arm_against_gravity():
    arm = lw.Model.builtin("arm2")
    data = arm.data()
    target = np.array([0.3, -0.2])

    def pd_gravity(t, q, v):
        return 400.0 * (target - q) - 40.0 * v + lw.compute_generalized_gravity(arm, data, q)

    run = lw.simulate(arm, pd_gravity, duration=2.0, rate=1000.0)
    np.testing.assert_allclose(run.position[-1], target, atol=1e-3)
    with pytest.raises(ZeroDivisionError):
        lw.simulate(arm, lambda t, q, v: 1 / 0, duration=0.1)
    with pytest.raises(lw.DimensionError):
        lw.simulate(arm, lambda t, q, v: np.zeros(3), duration=0.1)


def test_the_mock_hardware_follows_the_reference_exactly():
    arm = lw.Model.builtin("arm2")
    reference = lw.Trajectory.quintic([0.0, 0.0], [1.0, -0.5], duration=1.0)
    run = lw.track(arm, reference, backend="mock", rate=100.0)
    assert run.backend == "mock" and run.position.shape == (101, 2)
    # Position commands become the states at the next read: exactly one period behind.
    np.testing.assert_allclose(run.position[1:], run.reference[:-1], rtol=0, atol=1e-12)
    assert 0 < run.rms_error().max() < 0.02
    with pytest.raises(lw.ControlError, match="mirrors commands"):
        lw.simulate(arm, lambda t, q, v: np.zeros(2), duration=0.1, backend="mock")
    with pytest.raises(lw.ControlError, match="unknown backend"):
        lw.track(arm, reference, backend="gazebo")
