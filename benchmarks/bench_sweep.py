"""Sweep throughput: landings per second, serial, on a local process pool, and on Dask.

    python benchmarks/bench_sweep.py [--landings 40] [--repeats 3]

Each landing is the paper's subject with bone contact, landing from 0.5 m with the impact
map's velocities, simulated for 1 s at the default tolerances. Prints median wall times.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import numpy as np

import kneelig
from kneelig.sweep import sweep


def timed(run, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--landings", type=int, default=40)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-dask", action="store_true")
    args = parser.parse_args()
    base = kneelig.Parameters.paper(bone_contact=True)
    grid = [{"knee_flexion": float(k)} for k in np.deg2rad(np.linspace(40, 115, args.landings))]
    print(
        f"{args.landings} landings, median of {args.repeats}; {os.cpu_count()} cores, "
        f"{platform.processor() or platform.machine()}, Python {platform.python_version()}"
    )
    rows = [("serial (processes=1)", lambda: sweep(base, grid, processes=1))]
    rows.append((f"process pool (processes={os.cpu_count()})", lambda: sweep(base, grid)))
    cluster = client = None
    if not args.no_dask:
        from dask.distributed import Client, LocalCluster

        cluster = LocalCluster(
            n_workers=os.cpu_count(),
            threads_per_worker=1,
            host="127.0.0.1",
            dashboard_address=None,
        )
        client = Client(cluster)
        sweep(base, grid[:2], client=client)  # warm the workers
        rows.append(
            (
                f"Dask LocalCluster ({os.cpu_count()} workers)",
                lambda: sweep(base, grid, client=client),
            )
        )
    serial = None
    print(f"{'where':40s} {'median [s]':>11s} {'landings/s':>11s} {'speed-up':>9s}")
    for label, run in rows:
        seconds = timed(run, args.repeats)
        serial = serial or seconds
        print(
            f"{label:40s} {seconds:11.2f} {args.landings / seconds:11.1f} {serial / seconds:9.2f}"
        )
    if client is not None:
        client.close()
        cluster.close()


if __name__ == "__main__":
    main()
