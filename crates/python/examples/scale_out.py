"""Sweep many inverse-kinematics problems across processes — on this machine, or on a cluster.

10 000 random reachable targets of the Panda's hand are cut into chunks; each chunk is solved by
one task (`IkSolver.solve_many`, which releases the GIL), and the results are gathered in order.
The model travels to the workers by pickling (it is rebuilt there from its URDF text), so nothing
but `linkwork` has to be installed on them.

    python scale_out.py                                 # processes of this machine (stdlib)
    python scale_out.py --backend ray                   # Ray, a local cluster started for the run
    python scale_out.py --backend ray --address auto    # an existing Ray cluster (`ray start`)
    python scale_out.py --backend dask                  # dask.distributed's LocalCluster
    python scale_out.py --backend dask --address tcp://scheduler:8786

Ray and dask are not dependencies of linkwork: `pip install ray` or `pip install "dask[distributed]"`
where you want them.
"""

import argparse
import concurrent.futures
import os
import time

import numpy as np

import linkwork as lw

FRAME = "tool"  # the built-in Panda's flange


def targets(model, count, seed):
    """Reachable targets: the hand's placements at random configurations."""
    qs = np.array([model.random_configuration(seed=seed + k) for k in range(count)])
    return lw.frame_placements_batch(model, qs, FRAME)


def solve_chunk(model, chunk, seed):
    """One task: a solver per chunk (reproducible for its seed); configurations and flags."""
    solver = lw.IkSolver(model, FRAME, seed=seed)
    qs, converged = solver.solve_many(chunk)
    return qs, np.asarray(converged)


def run_processes(model, chunks, workers):
    with concurrent.futures.ProcessPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(solve_chunk, model, c, k) for k, c in enumerate(chunks)]
        return [f.result() for f in futures]


def run_ray(model, chunks, address):
    import ray

    ray.init(address=address, ignore_reinit_error=True)
    task = ray.remote(solve_chunk)
    shared = ray.put(model)
    results = ray.get([task.remote(shared, c, k) for k, c in enumerate(chunks)])
    ray.shutdown()
    return results


def run_dask(model, chunks, address, workers):
    from dask.distributed import Client, LocalCluster

    cluster = None if address else LocalCluster(n_workers=workers, threads_per_worker=1)
    with Client(address or cluster) as client:
        shared = client.scatter(model, broadcast=True)
        futures = [client.submit(solve_chunk, shared, c, k) for k, c in enumerate(chunks)]
        results = client.gather(futures)
    if cluster is not None:
        cluster.close()
    return results


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--backend", choices=["processes", "ray", "dask"], default="processes")
    parser.add_argument("--address", default=None, help="an existing Ray or dask cluster")
    parser.add_argument("--targets", type=int, default=10_000)
    parser.add_argument("--chunk", type=int, default=500)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 2)
    args = parser.parse_args(argv)

    model = lw.Model.builtin("panda")
    goal = targets(model, args.targets, seed=1)
    chunks = [goal[k : k + args.chunk] for k in range(0, len(goal), args.chunk)]
    start = time.perf_counter()
    if args.backend == "processes":
        results = run_processes(model, chunks, args.workers)
    elif args.backend == "ray":
        results = run_ray(model, chunks, args.address)
    else:
        results = run_dask(model, chunks, args.address, args.workers)
    elapsed = time.perf_counter() - start
    qs = np.concatenate([q for q, _ in results])
    converged = np.concatenate([c for _, c in results])
    reached = lw.frame_placements_batch(model, qs, FRAME)
    error = np.abs(reached - goal).max(axis=(1, 2))
    print(
        f"{args.backend}: {len(qs)} targets in {len(chunks)} tasks, {elapsed:.2f} s; "
        f"{int(converged.sum())} converged, largest placement error {error[converged].max():.1e}"
    )
    assert qs.shape == (args.targets, model.nq)
    return int(converged.sum())


if __name__ == "__main__":
    main()
