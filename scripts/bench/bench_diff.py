#!/usr/bin/env python3
"""Benchmark of meshfilters.diff: time per metric and total for two ~100k-face mesh pairs.

    python3 scripts/bench/bench_diff.py [--repeat 5]

Case 1: a sphere of 101,568 faces (a subdivided cube projected on the sphere) against a
copy displaced along the normals by a smooth bump of 0.5 % of the radius plus noise.
Case 2: ../shared/data/stanford-dragon-res2.ply.gz (100,250 vertices, 202,520 faces)
against a copy with Gaussian noise of 0.3 mean edge lengths (seed 1); skipped when the
shared data folder is missing. Reading the files is not timed (the arrays are passed in);
each row is the fastest of --repeat runs (wall clock), with its CPU time.
"""
from __future__ import annotations

import argparse
import os
import platform
import sys
import time

import numpy as np

from meshfilters.diff import diff_meshes  # noqa: E402
from meshfilters.mesh_files import load_mesh  # noqa: E402

from common import DATA  # noqa: E402
STAGES = ("distances", "displacement", "normals", "bbox", "topology", "volume")


def cube_sphere(n: int):
    """Unit sphere from an n x n grid on each cube side: 6 (n+1)^2 points welded, 12 n^2 faces."""
    t = np.linspace(-1, 1, n + 1)
    u, v = (a.ravel() for a in np.meshgrid(t, t, indexing="ij"))
    i, j = (a.ravel() for a in np.meshgrid(np.arange(n), np.arange(n), indexing="ij"))
    a, b = i * (n + 1) + j, (i + 1) * (n + 1) + j
    quads = np.vstack([np.column_stack([a, b, b + 1]), np.column_stack([a, b + 1, a + 1])])
    Vs, Fs, base = [], [], 0
    for axis in range(3):
        for sign in (-1.0, 1.0):
            P = np.empty((len(u), 3))
            P[:, axis], P[:, (axis + 1) % 3], P[:, (axis + 2) % 3] = sign, u, v
            Fs.append((quads if sign > 0 else quads[:, ::-1]) + base)
            Vs.append(P)
            base += len(P)
    V, F = np.vstack(Vs), np.vstack(Fs)
    _, first, inverse = np.unique(np.round(V * 1e9).astype(np.int64), axis=0,
                                  return_index=True, return_inverse=True)
    V = V[first]
    return V / np.linalg.norm(V, axis=1, keepdims=True), inverse.ravel()[F]


def cases():
    V, F = cube_sphere(92)
    rng = np.random.default_rng(1)
    bump = 0.005 * np.exp(-8 * np.sum((V - [0, 0, 1]) ** 2, axis=1))
    W = V * (1 + bump + rng.normal(0, 2e-4, len(V)))[:, None]
    yield "sphere vs displaced", (V, F), (W, F)
    path = DATA / "stanford-dragon-res2.ply.gz"
    if not path.exists():
        print(f"# skipped the dragon: {path} is missing", file=sys.stderr)
        return
    m = load_mesh(path)
    e = m.V[m.F[:, [0, 1, 2]]] - m.V[m.F[:, [1, 2, 0]]]
    mean_edge = float(np.linalg.norm(e, axis=2).mean())
    noisy = m.V + np.random.default_rng(1).normal(0, 0.3 * mean_edge, m.V.shape)
    yield "dragon-res2 vs noisy", (m.V, m.F), (noisy, m.F)


def bench(expected, actual, repeat: int, parallel: bool):
    """(wall s, CPU s of this process, report) of the fastest run."""
    best = None
    for _ in range(repeat):
        t0 = os.times()
        w0 = time.perf_counter()
        report = diff_meshes(expected, actual, parallel=parallel)
        wall = time.perf_counter() - w0
        t1 = os.times()
        cpu = sum(t1[i] - t0[i] for i in range(4))  # user, system, children user, system
        if best is None or wall < best[0]:
            best = (wall, cpu, report)
    return best


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = float("nan")
    print(f"# meshfilters diff benchmark: {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} cores, Python {platform.python_version()}, numpy {np.__version__}, "
          f"load average {load:.2f} at start, best of {args.repeat}")
    print()
    head = (["case", "faces (E/A)", "query points", "threads"] + [f"{s} s" for s in STAGES]
            + ["total s", "CPU s"])
    rows = []
    diff_meshes(*next(iter(cases()))[1:])  # warm up: imports of scipy and igl
    for name, E, A in cases():
        for parallel in (True, False):
            wall, cpu, r = bench(E, A, args.repeat, parallel)
            c = r.counts
            n_queries = 2 * (c["expected_vertices"] + c["expected_faces"])
            rows.append([name, f"{c['expected_faces']}/{c['actual_faces']}", str(n_queries),
                         "default" if parallel else "1"]
                        + [f"{r.timings[s]:.3f}" for s in STAGES] + [f"{wall:.3f}", f"{cpu:.2f}"])
    print("| " + " | ".join(head) + " |")
    print("|" + "|".join("---" if i == 0 else "---:" for i in range(len(head))) + "|")
    for row in rows:
        print("| " + " | ".join(row) + " |")
    print()
    print("total = wall clock of diff_meshes() on arrays in memory (reading files not included); "
          "distances = both directions, vertices and face centroids to the other surface; "
          "threads: default = the distance queries on the idle processors (parallel=True, the default), "
          "1 = parallel=False; CPU = user + system.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
