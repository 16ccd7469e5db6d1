"""Times OMPL's RRTConnect (the `ompl` wheel, Python bindings) on linkwork's planning benchmark
problems, for `cargo xtask bench-compare planning`.

Usage:
  ompl_planning.py solve PROBLEMS.json SEEDS OUT.json
  ompl_planning.py check-logs DB LOG...
  ompl_planning.py reference-log PROBLEMS.json OUT.log

`solve`: for every problem of PROBLEMS.json (written by linkwork's `planning` bench) and every
seed 1..SEEDS, a fresh SimpleSetup made after `ompl.util.RNG.setSeed(seed)` (OMPL's RNGs draw
their seeds from that generator when they are made, so the same seed gives the same path: the
script checks it), a RealVectorStateSpace with the problem's bounds, the state validity checking
resolution of the problem (a fraction of the space's maximum extent, which for a
RealVectorStateSpace is the bounds' diagonal, as linkwork's resolution), RRTConnect with range
0.2 x the maximum extent, and a Python validity checker (inside the bounds and outside every
closed box). Each seed is solved twice:

- plain: `ss.solve(time_limit)` timed by `ss.getLastPlanComputationTime()` (the planner's own
  time; setup is done before), by wall clock around the call and by the CPU time of the thread
  (`time.thread_time`, which a loaded machine does not inflate), then `ss.simplifySolution()`
  timed by `getLastSimplificationTime()`;
- instrumented: the same seed with the checker's body timed by `time.perf_counter` and counted,
  for the share of OMPL's time spent in the Python checker.

It also measures the cost of one call of a Python checker from C++ (`si.isValid` with a trivial
Python checker minus with OMPL's C++ `AllValidStateValidityChecker`), so that the time OMPL would
take with a free C++ checker can be estimated as plan time - checker body time - calls x call
cost. Prints progress on stderr and writes OUT.json.

`check-logs`: reads benchmark logs with OMPL's own `ompl.tools.readBenchmarkLog` (what
`ompl_benchmark_statistics.py` does) into the SQLite database DB and prints, as JSON, per log
file the experiment name and per planner its number of runs and of solved runs.

`reference-log`: runs OMPL's own `ompl.tools.Benchmark` (2 runs of RRTConnect) on the first
problem and saves its log, the format reference for linkwork's writer.
"""

import contextlib
import json
import os
import platform
import sqlite3
import statistics
import sys
import time
from importlib.metadata import version

from ompl import base as ob
from ompl import geometric as og
from ompl import tools as ot
from ompl import util as ou


def make_valid(p):
    """The validity of problem `p`: inside the bounds and outside every closed box."""
    d = p["dimension"]
    blo, bhi = p["bounds"]["lo"], p["bounds"]["hi"]
    boxes = [(o["lo"], o["hi"]) for o in p["obstacles"]]
    idx = range(d)

    def valid(state):
        x = [state[i] for i in idx]
        for i in idx:
            if not blo[i] <= x[i] <= bhi[i]:
                return False
        for lo, hi in boxes:
            for i in idx:
                if x[i] < lo[i] or x[i] > hi[i]:
                    break
            else:
                return False
        return True

    return valid


def timed(valid, stats):
    """`valid` counted and its body timed into stats = [calls, seconds]."""
    clock = time.perf_counter

    def checker(state):
        t = clock()
        r = valid(state)
        stats[1] += clock() - t
        stats[0] += 1
        return r

    return checker


def make_setup(p, checker, seed):
    """A fresh SimpleSetup of problem `p`, every OMPL RNG in it seeded from `seed`."""
    ou.RNG.setSeed(seed)
    d = p["dimension"]
    space = ob.RealVectorStateSpace(d)
    bounds = ob.RealVectorBounds(d)
    for i in range(d):
        bounds.setLow(i, p["bounds"]["lo"][i])
        bounds.setHigh(i, p["bounds"]["hi"][i])
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(checker)
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(p["resolution"])
    start, goal = space.allocState(), space.allocState()
    for i in range(d):
        start[i] = p["start"][i]
        goal[i] = p["goal"][i]
    ss.setStartAndGoalStates(start, goal)
    planner = og.RRTConnect(si)
    planner.setRange(p["range"] * space.getMaximumExtent())
    planner.setIntermediateStates(False)
    ss.setPlanner(planner)
    ss.setup()
    return ss, space


def states(path, d):
    return [[path.getState(i)[j] for j in range(d)] for i in range(path.getStateCount())]


def call_cost():
    """Seconds per C++ -> Python validity call: si.isValid with a trivial Python checker minus
    with OMPL's C++ AllValidStateValidityChecker (median of 5 rounds of 50 000 calls)."""
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0.0)
    bounds.setHigh(1.0)
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    state = space.allocState()
    state[0], state[1] = 0.5, 0.5
    n = 50_000

    def per_call():
        # CPU time of this thread: what the calls cost, not how long a loaded machine made them
        # wait.
        t = time.thread_time()
        for _ in range(n):
            si.isValid(state)
        return (time.thread_time() - t) / n

    python, cpp = [], []
    for _ in range(5):
        si.setStateValidityChecker(lambda s: True)
        python.append(per_call())
        si.setStateValidityChecker(ob.AllValidStateValidityChecker(si))
        cpp.append(per_call())
    return max(0.0, statistics.median(python) - statistics.median(cpp)), statistics.median(cpp)


def solve_one(p, seed, keep):
    d = p["dimension"]
    valid = make_valid(p)
    limit = p["time_limit"]
    # Plain: the time OMPL takes with this checker.
    ss, space = make_setup(p, valid, seed)
    keep.append((ss, space))
    cpu, t = time.thread_time(), time.perf_counter()
    ss.solve(limit)
    wall, cpu = time.perf_counter() - t, time.thread_time() - cpu
    plan = ss.getLastPlanComputationTime()
    solved = ss.haveExactSolutionPath()
    rec = {
        "problem": p["name"],
        "seed": seed,
        "solved": solved,
        "plan_s": plan,
        "wall_s": wall,
        "cpu_s": cpu,
    }
    raw = None
    if solved:
        path = ss.getSolutionPath()
        raw = states(path, d)
        rec["raw_length"] = path.length()
        rec["raw_states"] = len(raw)
        ss.simplifySolution()
        rec["simplify_s"] = ss.getLastSimplificationTime()
        simplified = ss.getSolutionPath()
        rec["length"] = simplified.length()
        rec["states"] = simplified.getStateCount()
        # OMPL's own check of the simplified path (states and motions at the resolution).
        rec["simplified_valid"] = bool(simplified.check())
    # Instrumented: the same seed, the checker counted and timed.
    stats = [0, 0.0]
    ss, space = make_setup(p, timed(valid, stats), seed)
    keep.append((ss, space))
    stats[:] = [0, 0.0]
    ss.solve(limit)
    rec["instrumented_plan_s"] = ss.getLastPlanComputationTime()
    rec["checks"], rec["checker_s"] = stats[0], stats[1]
    if solved:
        rec["deterministic"] = ss.haveExactSolutionPath() and states(ss.getSolutionPath(), d) == raw
        stats[:] = [0, 0.0]
        ss.simplifySolution()
        rec["instrumented_simplify_s"] = ss.getLastSimplificationTime()
        rec["simplify_checks"], rec["simplify_checker_s"] = stats[0], stats[1]
    return rec


def solve(problems_path, seeds, out_path):
    ou.setLogLevel(ou.LOG_NONE)
    problems = json.load(open(problems_path))
    cost, cpp_call = call_cost()
    records, keep = [], []
    for p in problems:
        t0 = time.perf_counter()
        for seed in range(1, seeds + 1):
            records.append(solve_one(p, seed, keep))
            # Free the setups of earlier seeds: they hold every tree state.
            del keep[:-2]
        mine = [r for r in records if r["problem"] == p["name"]]
        print(
            "  ompl %-16s %d/%d solved, median %.2f ms (%.0f s)"
            % (
                p["name"],
                sum(r["solved"] for r in mine),
                seeds,
                1e3 * statistics.median(r["plan_s"] for r in mine),
                time.perf_counter() - t0,
            ),
            file=sys.stderr,
        )
    out = {
        "ompl_version": version("ompl"),
        "python": platform.python_version(),
        "call_cost_s": cost,
        "cpp_isvalid_from_python_s": cpp_call,
        "records": records,
    }
    with open(out_path, "w") as f:
        json.dump(out, f, indent=1)


def check_logs(db, logs):
    if os.path.exists(db):
        os.remove(db)
    # The reader reports each file and planner on standard output, where the JSON goes.
    with contextlib.redirect_stdout(sys.stderr):
        ot.readBenchmarkLog(db, logs, False)
    conn = sqlite3.connect(db)
    c = conn.cursor()
    result = []
    for exp_id, name, version_ in c.execute(
        "SELECT id, name, version FROM experiments ORDER BY id"
    ).fetchall():
        planners = {}
        rows = c.execute(
            "SELECT plannerConfigs.name, COUNT(*), SUM(runs.solved) FROM runs "
            "JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id "
            "WHERE runs.experimentid = ? GROUP BY plannerConfigs.name",
            (exp_id,),
        ).fetchall()
        for planner, runs, solved in rows:
            planners[planner] = {"runs": runs, "solved": solved}
        result.append({"experiment": name, "version": version_, "planners": planners})
    print(json.dumps(result))


def reference_log(problems_path, out):
    ou.setLogLevel(ou.LOG_NONE)
    p = json.load(open(problems_path))[0]
    ss, space = make_setup(p, make_valid(p), 1)
    bench = ot.Benchmark(ss, p["name"])
    bench.addPlanner(og.RRTConnect(ss.getSpaceInformation()))
    req = ot.Request()
    req.maxTime, req.runCount = p["time_limit"], 2
    req.displayProgress, req.saveConsoleOutput = False, False
    bench.benchmark(req)
    bench.saveResultsToFile(out)


def main():
    cmd = sys.argv[1] if len(sys.argv) > 1 else ""
    if cmd == "solve" and len(sys.argv) == 5:
        solve(sys.argv[2], int(sys.argv[3]), sys.argv[4])
    elif cmd == "check-logs" and len(sys.argv) >= 4:
        check_logs(sys.argv[2], sys.argv[3:])
    elif cmd == "reference-log" and len(sys.argv) == 4:
        reference_log(sys.argv[2], sys.argv[3])
    else:
        sys.exit(__doc__)
    sys.stdout.flush()
    sys.stderr.flush()
    # nanobind reports the bindings' leaked objects at interpreter exit: not ours to fix, and
    # noise in the xtask's output.
    os._exit(0)


main()
