"""The Python surface itself: models and their pickling, wrong input as exceptions (never a
crash), batched calls equal to the single ones, the GIL released in long calls, trajectories."""

import pickle
import threading
import time

import numpy as np
import pytest

import linkwork as lw
from conftest import ROBOTS, ROOT


@pytest.fixture(scope="module")
def panda():
    """The Panda arm of example-robot-data (with its masses; the built-in Panda has none)."""
    return lw.Model.from_urdf(str(ROBOTS["panda_arm"][0]))


def test_builtin_robots_and_properties(panda):
    names = [name for name, _ in lw.builtin_robots()]
    assert "puma560" in names and "panda" in names and len(names) >= 10
    assert (panda.nq, panda.nv) == (7, 7)
    assert panda.joint_names[0] == "universe" and len(panda.joint_names) == panda.njoints
    assert panda.lower_limits.shape == (7,) and (panda.lower_limits < panda.upper_limits).all()
    assert not panda.has_dh_table and not panda.floating and panda.total_mass > 10
    assert lw.Model.builtin("panda").has_dh_table
    assert "panda" in repr(panda)
    q = panda.random_configuration(seed=3)
    assert panda.within_limits(q)
    np.testing.assert_array_equal(q, panda.random_configuration(seed=3))


def test_floating_root_adds_a_free_flyer():
    biped = lw.Model.load(str(ROBOTS["biped_floating"][0]), floating=True)
    assert biped.floating and biped.nq == biped.nv + 1


def test_models_pickle_and_keep_their_results(panda):
    data = panda.data()
    q, v, a = panda.random_configuration(seed=1), np.ones(7), np.ones(7)
    tau = lw.rnea(panda, data, q, v, a)
    for model in [panda, lw.Model.from_urdf(str(ROBOTS["ur5"][0])), panda.with_gravity([0, 0, -1.62])]:
        copy = pickle.loads(pickle.dumps(model))
        assert copy.nq == model.nq and copy.joint_names == model.joint_names
        np.testing.assert_array_equal(copy.gravity, model.gravity)
        qm = model.random_configuration(seed=2)
        vm = np.ones(model.nv)
        np.testing.assert_array_equal(
            lw.rnea(copy, copy.data(), qm, vm, vm), lw.rnea(model, model.data(), qm, vm, vm)
        )
    # Gravity survives pickling (the built-in Panda has no masses: the UR5 has).
    ur5 = lw.Model.builtin("ur5")
    q6, ones = ur5.random_configuration(seed=1), np.ones(6)
    earth = lw.rnea(ur5, ur5.data(), q6, ones, ones)
    moon = pickle.loads(pickle.dumps(ur5.with_gravity([0, 0, -1.62])))
    assert not np.allclose(lw.rnea(moon, moon.data(), q6, ones, ones), earth)
    assert np.isfinite(tau).all()


def test_models_from_text_and_dh():
    text = ROBOTS["ur5"][0].read_text()
    ur5 = lw.Model.from_urdf_string(text, name="ur5_robot.urdf")
    assert ur5.nv == 6
    again = lw.Model.from_urdf_string(ur5.to_urdf())
    assert again.nq == ur5.nq
    planar = lw.Model.from_dh(
        {
            "name": "two",
            "convention": "classic",
            "links": [
                {"a": 1.0, "alpha": 0.0, "d": 0.0, "qlim": [-3.0, 3.0]},
                {"a": 1.0, "alpha": 0.0, "d": 0.0, "qlim": [-3.0, 3.0]},
            ],
        }
    )
    assert planar.nq == 2 and planar.has_dh_table


def test_wrong_input_raises_named_exceptions(panda):
    data = panda.data()
    q = np.zeros(7)
    with pytest.raises(lw.DimensionError, match="q has 3 values, expected 7"):
        lw.rnea(panda, data, np.zeros(3), q, q)
    with pytest.raises(ValueError):  # DimensionError is a ValueError too
        lw.rnea(panda, data, q, np.zeros((7, 1)), q)
    with pytest.raises(lw.NonFiniteError, match=r"v\[2\]"):
        lw.rnea(panda, data, q, np.array([0, 0, np.nan, 0, 0, 0, 0.0]), q)
    with pytest.raises(lw.NonFiniteError):
        lw.aba(panda, data, q, q, np.full(7, np.inf))
    with pytest.raises(TypeError):
        lw.rnea(panda, data, "abc", q, q)
    with pytest.raises(TypeError, match="real numbers, got dtype complex128"):
        lw.rnea(panda, data, q + 0j, q, q)
    with pytest.raises(TypeError, match="real numbers"):
        lw.rnea(panda, data, [True] * 7, q, q)
    with pytest.raises(lw.DimensionError, match="another Model"):
        lw.rnea(panda, lw.Model.builtin("ur5").data(), q, q, q)
    with pytest.raises(lw.UnknownNameError, match="no frame"):
        lw.compute_frame_placement(panda, data, q, "no_such_frame")
    with pytest.raises(lw.UnknownNameError):
        lw.compute_frame_placement(panda, data, q, 10_000)
    with pytest.raises(lw.UnknownNameError, match="unknown robot"):
        lw.Model.builtin("r2d2")
    with pytest.raises(lw.UrdfError, match="malformed XML"):
        lw.Model.from_urdf_string("<robot name='x'><link name='a'></robot>")
    with pytest.raises(lw.UrdfError):
        lw.Model.from_urdf("/no/such/file.urdf")
    with pytest.raises(lw.GeometryError):
        lw.IkSolver(panda, "panda_link8").solve(np.ones((4, 4)))
    with pytest.raises(lw.DimensionError):
        lw.IkSolver(panda, "panda_link8").solve(np.eye(3))
    with pytest.raises(lw.KinematicsError):
        lw.AnalyticIk(panda)  # 7 joints: no closed form
    with pytest.raises(lw.TrajectoryError):
        lw.Trajectory.cubic_spline([[0.0], [1.0]], [1.0, 0.5])
    with pytest.raises(ValueError, match="positive"):
        lw.Trajectory.trapezoid([0.0], [1.0], -1.0, 1.0)
    with pytest.raises(lw.NonFiniteError):
        lw.Trajectory.jerk_limited([0.0], [1.0], 1.0, 1.0, 1.0).sample(np.nan)
    # Every error is a LinkworkError, and the classes say where they come from.
    assert issubclass(lw.UrdfError, lw.DescriptionError)
    assert all(issubclass(c, lw.LinkworkError) for c in [lw.DimensionError, lw.PlanningError])
    assert lw.DimensionError.__module__ == "linkwork"


def test_lists_ints_and_strided_views_are_accepted(panda):
    data = panda.data()
    ref = lw.rnea(panda, data, np.zeros(7), np.zeros(7), np.ones(7))
    np.testing.assert_array_equal(lw.rnea(panda, data, [0] * 7, np.zeros(7, dtype=int), [1.0] * 7), ref)
    strided = np.zeros(14)[::2]
    np.testing.assert_array_equal(lw.rnea(panda, data, strided, strided, np.ones(7)), ref)


def unaligned(values):
    """`values` as a float64 array whose data is not 8-byte aligned (as dask deserialises)."""
    values = np.asarray(values, dtype=float)
    buffer = np.zeros(values.nbytes + 1, dtype=np.uint8)
    view = np.frombuffer(buffer.data, dtype=np.float64, count=values.size, offset=1).reshape(values.shape)
    view[...] = values
    assert not view.flags.aligned
    return view


def test_unaligned_arrays_are_read_by_copy(panda):
    data = panda.data()
    q = panda.random_configuration(seed=9)
    ref = lw.rnea(panda, data, q, q, q)
    np.testing.assert_array_equal(lw.rnea(panda, data, unaligned(q), unaligned(q), unaligned(q)), ref)
    qs = np.array([panda.random_configuration(seed=k) for k in range(4)])
    np.testing.assert_array_equal(lw.rnea_batch(panda, unaligned(qs), qs, qs), lw.rnea_batch(panda, qs, qs, qs))
    targets = lw.frame_placements_batch(panda, qs, "panda_link8")
    _, converged = lw.IkSolver(panda, "panda_link8").solve_many(unaligned(targets))
    assert all(converged)
    assert lw.IkSolver(panda, "panda_link8").solve(unaligned(targets[0])).converged


def test_batches_equal_single_calls(panda):
    rng = np.random.default_rng(5)
    n = 50
    qs = np.array([panda.random_configuration(seed=k) for k in range(n)])
    vs, acc = rng.uniform(-1, 1, (n, 7)), rng.uniform(-1, 1, (n, 7))
    data = panda.data()
    tau = lw.rnea_batch(panda, qs, vs, acc)
    ddq = lw.aba_batch(panda, qs, vs, tau, threads=2)
    masses = lw.crba_batch(panda, qs)
    assert tau.shape == (n, 7) and ddq.shape == (n, 7) and masses.shape == (n, 7, 7)
    for k in range(n):
        np.testing.assert_array_equal(tau[k], lw.rnea(panda, data, qs[k], vs[k], acc[k]))
        np.testing.assert_array_equal(masses[k], lw.crba(panda, data, qs[k]))
    np.testing.assert_allclose(ddq, acc, rtol=0, atol=1e-9)
    frames = lw.frame_placements_batch(panda, qs, "panda_link8")
    np.testing.assert_array_equal(frames[7], lw.compute_frame_placement(panda, data, qs[7], "panda_link8"))
    with pytest.raises(lw.DimensionError, match="rows"):
        lw.rnea_batch(panda, qs, vs[:3], acc)
    bad = qs.copy()
    bad[4, 2] = np.nan
    with pytest.raises(lw.NonFiniteError, match=r"qs\[4, 2\]"):
        lw.rnea_batch(panda, bad, vs, acc)


def progress_while(work):
    """How often the main thread counted while `work` ran in another thread."""
    done = threading.Event()
    started = threading.Event()

    def run():
        started.set()
        work()
        done.set()

    t = threading.Thread(target=run)
    t.start()
    started.wait()
    time.sleep(0.001)
    count = 0
    while not done.is_set():
        count += 1
    t.join()
    return count


def test_long_calls_release_the_gil(panda):
    n = 40_000
    qs = np.tile(panda.neutral(), (n, 1))
    zeros = np.zeros((n, 7))
    counted = progress_while(lambda: lw.rnea_batch(panda, qs, zeros, zeros, threads=1))
    # The positive control: a C loop that holds the GIL lets the main thread count (almost) never.
    held = progress_while(lambda: sum(range(30_000_000)))
    assert counted > 1000, counted
    assert held < 100 < counted, (held, counted)


def test_trajectories_sample_and_vectorise():
    t = lw.Trajectory.trapezoid([0.0, 0.0], [1.0, -2.0], [1.0, 1.0], [2.0, 2.0])
    assert t.dim == 2 and t.kind == "trapezoid" and t.duration > 2.0
    p, v, a = t.sample(t.duration)
    np.testing.assert_allclose(p, [1.0, -2.0], atol=1e-12)
    ts = np.linspace(0.0, t.duration, 101)
    ps, vs, accs = t.sample_many(ts)
    for k in [0, 33, 100]:
        np.testing.assert_array_equal(ps[k], t.sample(ts[k])[0])
    assert (np.abs(vs) <= 1.0 + 1e-12).all()
    spline = lw.Trajectory.cubic_spline([[0.0], [1.0], [0.0]], [0.0, 1.0, 2.0])
    assert spline.duration == 2.0 and spline.continuity == "C2"
    quintic = lw.Trajectory.quintic([0.0], [1.0], 2.0)
    np.testing.assert_allclose(quintic.sample(1.0)[0], [0.5], atol=1e-12)
    topp = lw.Trajectory.time_optimal([[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]], 1.0, 2.0)
    vs = topp.sample_many(np.linspace(0, topp.duration, 500))[1]
    assert topp.duration > 2.0 and (np.abs(vs) <= 1.0 + 1e-6).all()
    _, _, _, jerk = lw.Trajectory.jerk_limited([0.0], [1.0], 1.0, 1.0, 5.0).sample(0.1, jerk=True)
    assert abs(jerk[0] - 5.0) < 1e-9


def test_the_scale_out_example_runs_across_processes(monkeypatch):
    import importlib

    # Importable by name, so that its task function pickles to the worker processes.
    monkeypatch.syspath_prepend(str(ROOT / "crates/python/examples"))
    scale_out = importlib.import_module("scale_out")
    converged = scale_out.main(["--targets", "200", "--chunk", "50", "--workers", "2"])
    assert converged >= 195


def test_the_type_stubs_cover_the_module():
    import ast

    stub = ROOT / "crates/python/python/linkwork/_linkwork.pyi"
    tree = ast.parse(stub.read_text())
    declared = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            declared.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            declared.add(node.target.id)
        elif isinstance(node, ast.Assign):
            declared.update(t.id for t in node.targets if isinstance(t, ast.Name))
    public = {name for name in dir(lw._linkwork) if not name.startswith("_")}
    assert len(public) > 60
    assert public - declared == set(), "names without a stub"
    # And every class's public methods and properties.
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    for name, node in classes.items():
        members = {m.name for m in node.body if isinstance(m, ast.FunctionDef)}
        members |= {m.target.id for m in node.body if isinstance(m, ast.AnnAssign)}
        members |= {t.id for m in node.body if isinstance(m, ast.Assign) for t in m.targets}
        runtime = getattr(lw._linkwork, name, None)
        if runtime is None or issubclass(runtime, BaseException):
            continue
        missing = {m for m in dir(runtime) if not m.startswith("_")} - members
        assert missing == set(), f"{name}: {missing} without a stub"


def test_garbage_never_panics(panda):
    """Every function of the module, called with garbage in every argument, raises an ordinary
    exception (or returns) — never a Rust panic (pyo3's PanicException)."""
    import inspect

    data = panda.data()
    garbage = [
        None,
        "x",
        [],
        np.zeros(0),
        np.full(7, np.nan),
        np.zeros((3, 3, 3)),
        unaligned(np.zeros(7)),
        np.zeros(7, dtype=np.complex128),
        10**30,
        -1,
        1e300,
    ]
    good = {
        "model": panda,
        "data": data,
        "q": np.zeros(7),
        "v": np.zeros(7),
        "a": np.zeros(7),
        "tau": np.zeros(7),
    }
    calls = 0
    for name in dir(lw._linkwork):
        function = getattr(lw._linkwork, name)
        if name.startswith("_") or not callable(function) or isinstance(function, type):
            continue
        try:
            parameters = list(inspect.signature(function).parameters)
        except (TypeError, ValueError):
            continue
        for k in range(len(parameters)):
            for bad in garbage:
                args = [good.get(p, np.zeros(7)) for p in parameters]
                args[k] = bad
                try:
                    function(*args)
                except Exception:
                    pass
                except BaseException as e:  # PanicException derives from BaseException
                    raise AssertionError(f"{name}({parameters[k]}={bad!r:.40}) panicked: {e}") from e
                calls += 1
    assert calls > 500
