#!/usr/bin/env python3
"""Peak memory per input size of every filter; prints the Markdown table of docs/memory.md.

    PYTHONPATH=. python3 scripts/bench/bench_memory.py > docs/memory.md
    PYTHONPATH=. python3 scripts/bench/bench_memory.py --quick   # 2 cloud sizes, 3 meshes
    (--clouds-only, --meshes-only: one half)

Each run is a child process: the input is loaded, one small warm-up call is made, the peak RSS
(VmHWM) is reset, the filter runs once; reported: the peak above the RSS before the call, per
input element, and the estimate the core refuses inputs by (memory_guard.cpp), which must stay
above every measured peak.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import numpy as np

from bench_denoise import load  # noqa: E402  (the benchmarks beside this one)
from bench_denoise_compare import reset_peak, snapshot, status_kb  # noqa: E402

CLOUD_SIZES = (54_000, 109_000, 218_000, 435_545)
SPARSIFY = {"l0": {}, "l1": {"regularization": "l1", "alpha": 0.3}, "octree": None}
MESHES = ("fandisk", "bunny-gmnf", "rabbit", "iron", "igea", "stanford-dragon")
DENOISE = ("high_order", "normals_only", "laplacian", "tv", "bilateral", "l0")
L0_MAX_FACES = 300_000  # l0 factorises 40 times: the dragon would take minutes


def worker(job: dict) -> dict:
    import meshfilters as mf
    from meshfilters import _core

    if job["kind"] == "cloud":
        P = load("stanford-dragon-points")[0]
        P = P[np.random.default_rng(1).permutation(len(P))[: job["n"]]] if job["n"] < len(P) else P
        params = SPARSIFY[job["method"]]

        def run(X):
            return mf.octree(X) if params is None else mf.sparsify(X, **params)

        run(P[:2000])
        base = status_kb("VmRSS")
        reset_peak()
        t = time.perf_counter()
        run(P)
        dt = time.perf_counter() - t
        est = _core.memory_estimate("sparsify" if params is not None else "octree", len(P), 3)
        return {"n": len(P), "peak_mb": status_kb("VmHWM") / 1024 - base / 1024, "seconds": dt, "estimate_mb": est / 2**20}
    V, F = load(job["mesh"])
    Vn = mf.add_noise(V, F, noise=0.15, seed=1)
    small_V, small_F = load("fandisk")
    mf.denoise(small_V, small_F, job["method"])
    base = status_kb("VmRSS")
    reset_peak()
    t = time.perf_counter()
    mf.denoise(Vn, F, job["method"])
    dt = time.perf_counter() - t
    est = _core.memory_estimate("l0" if job["method"] == "l0" else "denoise", len(V), len(F))
    return {"n": len(F), "v": len(V), "peak_mb": status_kb("VmHWM") / 1024 - base / 1024, "seconds": dt,
            "estimate_mb": est / 2**20}


def child(job: dict) -> dict:
    r = subprocess.run([sys.executable, __file__, "--worker", json.dumps(job)], capture_output=True, text=True,
                       env=dict(os.environ, OMP_WAIT_POLICY="PASSIVE"))
    if r.returncode != 0:
        return {"failed": (r.stderr.strip().splitlines() or [f"exit {r.returncode}"])[-1]}
    return json.loads(r.stdout.strip().splitlines()[-1])


def main() -> int:
    global CLOUD_SIZES, MESHES
    if len(sys.argv) > 2 and sys.argv[1] == "--worker":
        print(json.dumps(worker(json.loads(sys.argv[2]))))
        return 0
    if "--quick" in sys.argv:  # two cloud sizes, three meshes
        CLOUD_SIZES, MESHES = (109_000, 435_545), ("fandisk", "rabbit", "igea")
    snapshot()
    import meshfilters as mf

    print(f"# bench_memory: meshfilters {mf.__version__}, {os.cpu_count()} cores, "
          f"{os.sysconf('SC_PAGE_SIZE') * os.sysconf('SC_PHYS_PAGES') / 2**30:.0f} GiB\n")
    print("Peak resident memory of one call above the process's memory before it (MiB), per input element "
          "(bytes), and the core's estimate that inputs are refused by (must be above the peak).\n")
    print("## Sparsification (stanford-dragon-points, random subsets; k = 8)\n")
    print("| filter | points | peak MiB | bytes / point | estimate MiB | s |")
    print("|---|---|---|---|---|---|")
    for method in SPARSIFY if "--meshes-only" not in sys.argv else ():
        for n in CLOUD_SIZES:
            r = child({"kind": "cloud", "method": method, "n": n})
            if "failed" in r:
                print(f"| {method} | {n:,} | failed: {r['failed']} | | | |")
                continue
            print(f"| {method} | {r['n']:,} | {r['peak_mb']:.0f} | {r['peak_mb'] * 2**20 / r['n']:.0f} | "
                  f"{r['estimate_mb']:.0f} | {r['seconds']:.2f} |", flush=True)
    print("\n## Denoising (sigma 0.15 noise, default parameters)\n")
    print("| method | mesh | faces | peak MiB | bytes / face | estimate MiB | s |")
    print("|---|---|---|---|---|---|---|")
    sizes = {}
    for method in DENOISE if "--clouds-only" not in sys.argv else ():
        for mesh in MESHES:
            if method == "l0" and sizes.get(mesh, 0) > L0_MAX_FACES:
                continue
            r = child({"kind": "mesh", "method": method, "mesh": mesh})
            if "failed" in r:
                print(f"| {method} | {mesh} | | failed: {r['failed']} | | | |")
                continue
            sizes[mesh] = r["n"]
            print(f"| {method} | {mesh} | {r['n']:,} | {r['peak_mb']:.0f} | {r['peak_mb'] * 2**20 / r['n']:.0f} | "
                  f"{r['estimate_mb']:.0f} | {r['seconds']:.1f} |", flush=True)
    print(f"\nl0 is not run on meshes above {L0_MAX_FACES:,} faces here (40 factorisations take minutes).")
    return 0


if __name__ == "__main__":
    sys.exit(main())
