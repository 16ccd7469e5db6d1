"""Times TOPP-RA and Ruckig on the problems linkwork's trajectory benchmarks time, for
`cargo xtask bench-compare trajectory`.

Reads the fixtures the criterion benchmarks read (crates/trajectory/tests/fixtures/toppra.json
and ruckig.json) and prints `<criterion id>/<reference> <median ns>` per line:

- `trajectory/time_optimal/7dof_100/toppra`: TOPP-RA on the 12 velocity- and acceleration-limited
  paths, 100 grid intervals (101 gridpoints), cycled: the constraints, the `TOPPRA` instance
  and `compute_trajectory(0, 0)` (the sampleable result, as linkwork's `TimeOptimal::new`
  returns one). The path object is built outside the timing, as linkwork's spline is.
- `trajectory/time_optimal_torque/panda_100/toppra`: the same with the Panda's torque limits
  through Pinocchio's RNEA (called from Python, as toppra's torque constraint requires).
- `trajectory/jerk_limited/7dof/ruckig`: `Ruckig.calculate` on the 300 state-to-state problems,
  cycled, inputs built outside the timing.

Each figure is the median over rounds of one pass over all problems divided by their number.
Ruckig and TOPP-RA run their C++ and Cython cores; the Python call around each solve is part
of what a Python user pays and is included. Usage: trajectory_timer.py ROOT
"""

import json
import logging
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(sys.argv[1])
FIXTURES = ROOT / "crates/trajectory/tests/fixtures"
logging.disable(logging.CRITICAL)


def median_per_case(run, cases, rounds, warmup=2):
    for _ in range(warmup):
        for c in cases:
            run(c)
    per_case = []
    for _ in range(rounds):
        start = time.perf_counter_ns()
        for c in cases:
            run(c)
        per_case.append((time.perf_counter_ns() - start) / len(cases))
    return statistics.median(per_case)


def toppra_suite():
    import pinocchio as pin
    import toppra as ta
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    doc = json.loads((FIXTURES / "toppra.json").read_text())
    boxed, torque = [], []
    model = data = None
    for c in doc["cases"]:
        path = ta.SplineInterpolator(c["knots"], c["waypoints"], bc_type="clamped")
        vmax, amax = np.array(c["max_velocity"]), np.array(c["max_acceleration"])
        entry = {"path": path, "vmax": vmax, "amax": amax}
        if "max_torque" in c:
            if model is None:
                model = pin.buildModelFromUrdf(str(ROOT / c["robot"]))
                data = model.createData()
            entry["tmax"] = np.array(c["max_torque"])
            torque.append(entry)
        else:
            boxed.append(entry)

    def inv_dyn(q, qd, qdd):
        return pin.rnea(model, data, q, qd, qdd)

    def solve(e):
        constraints = [
            constraint.JointVelocityConstraint(np.vstack([-e["vmax"], e["vmax"]]).T),
            constraint.JointAccelerationConstraint(np.vstack([-e["amax"], e["amax"]]).T),
        ]
        if "tmax" in e:
            constraints.append(
                constraint.JointTorqueConstraint(
                    inv_dyn, np.vstack([-e["tmax"], e["tmax"]]).T, np.zeros(len(e["tmax"]))
                )
            )
        grid = np.linspace(0.0, e["path"].duration, 101)
        instance = algo.TOPPRA(constraints, e["path"], gridpoints=grid, parametrizer="ParametrizeConstAccel")
        return instance.compute_trajectory(0.0, 0.0)

    for e in boxed + torque:
        e["duration"] = solve(e).duration
    print(
        "toppra at 100 intervals: durations "
        + ", ".join(f"{e['duration']:.4f}" for e in boxed + torque)
        + " s",
        file=sys.stderr,
    )
    return {
        "trajectory/time_optimal/7dof_100/toppra": median_per_case(solve, boxed, 30),
        "trajectory/time_optimal_torque/panda_100/toppra": median_per_case(solve, torque, 10),
    }


def ruckig_suite():
    from ruckig import InputParameter, Ruckig, Trajectory

    doc = json.loads((FIXTURES / "ruckig.json").read_text())
    dofs = doc["dofs"]
    otg, out = Ruckig(dofs), Trajectory(dofs)
    inputs = []
    for c in doc["cases"]:
        inp = InputParameter(dofs)
        s, t, l = c["start"], c["target"], c["limits"]
        inp.current_position, inp.current_velocity = s["position"], s["velocity"]
        inp.current_acceleration = s["acceleration"]
        inp.target_position, inp.target_velocity = t["position"], t["velocity"]
        inp.target_acceleration = t["acceleration"]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = l["velocity"], l["acceleration"], l["jerk"]
        inputs.append(inp)
    return {
        "trajectory/jerk_limited/7dof/ruckig": median_per_case(lambda i: otg.calculate(i, out), inputs, 50)
    }


def main():
    measured = {}
    measured.update(toppra_suite())
    measured.update(ruckig_suite())
    for name, ns in measured.items():
        print(f"{name} {ns:.1f}")


if __name__ == "__main__":
    main()
