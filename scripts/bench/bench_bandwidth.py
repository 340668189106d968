"""Memory bandwidth of this machine with one and with two cores streaming at once: the ceiling of
every filter whose inner loop streams arrays larger than the caches (the ALM's conjugate-gradient
steps on the 871k-face dragon, docs/benchmarks_scaling.md). A filter that is bandwidth-bound
cannot run faster on two threads than the bandwidth grows from one core to two.

    python3 scripts/bench/bench_bandwidth.py [--repeat 20]

Each worker process times the triad a = b + s c (numpy, two passes: a = s c, then a += b; 4
arrays' worth of traffic counted, 32 bytes per element) on its own arrays, best of --repeat; with
two workers both start together (a barrier) and the aggregate is the sum of their rates. Sizes:
3 x 1 MB (L2), 3 x 8 MB (L3, 32 MB shared on this machine) and 3 x 320 MB (main memory).
"""
from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import platform
import time

import numpy as np


def worker(n, repeat, barrier, out):
    a, b, c = np.empty(n), np.ones(n), np.full(n, 0.5)
    np.multiply(c, 3.0, out=a)
    np.add(a, b, out=a)  # first touch
    barrier.wait()
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        np.multiply(c, 3.0, out=a)
        np.add(a, b, out=a)
        best = min(best, time.perf_counter() - t)
    out.put(32.0 * n / best / 1e9)


def measure(n, procs, repeat):
    barrier, out = mp.Barrier(procs), mp.Queue()
    ps = [mp.Process(target=worker, args=(n, repeat, barrier, out)) for _ in range(procs)]
    for p in ps:
        p.start()
    rates = [out.get() for _ in ps]
    for p in ps:
        p.join()
    return sum(rates)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=20)
    a = ap.parse_args()
    print(f"# memory bandwidth: {platform.machine()}, {os.cpu_count()} cores, numpy {np.__version__}, "
          f"load average {os.getloadavg()[0]:.2f} at start, best of {a.repeat}")
    print()
    print("| arrays | bytes per array | 1 core GB/s | 2 cores GB/s (sum) | 2 cores / 1 |")
    print("|---|---:|---:|---:|---:|")
    for label, n in (("L2-sized", 1 << 17), ("L3-sized", 1 << 20), ("main memory", 40_000_000)):
        reps = a.repeat * 20 if n < 10_000_000 else max(3, a.repeat // 4)  # cache-sized calls are short
        one, two = measure(n, 1, reps), measure(n, 2, reps)
        print(f"| {label} | {8 * n:,} | {one:.1f} | {two:.1f} | {two / one:.2f} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
