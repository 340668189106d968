"""Default thread count against one thread, idle and under load (issue 13 items 1-2).

Times every filter on a small and a large input (meshes: fandisk, rabbit; clouds: the bunny and
the dragon cloud), with one thread (OMP_NUM_THREADS=1, which the core honours as its ceiling)
and with the default (threads=0: the processors nothing else runs on), through pymeshlab (the
plugin, loaded first and second against pymeshlab's own libgomp) and through the numpy API.
The median and the worst of --repeat calls after one warm-up call are reported.

--pairing interleaved (the default): one child process per filter, door and state makes both
kinds of call in turn, in the order 1-default-default-1-1-default..., so that both see the same
load at the same moments; "1 thread" there is omp_set_num_threads(1) on the OpenMP runtime the
filter uses (the one libgomp mapped into the process: pymeshlab's own or the system's), which the
core takes as its ceiling as it takes OMP_NUM_THREADS=1. --pairing separate: a child process per
configuration with OMP_NUM_THREADS=1 for one thread (the first tables of
docs/benchmarks_threads.md): the two configurations then run seconds to minutes apart, and on a
loaded machine the difference between them is mostly the load's.

--background-load N starts N CPU-bound processes (busy loops) for the loaded rows and stops
them at the end (also on Ctrl-C or an error).

    nice -n 5 python scripts/bench/bench_threads.py --background-load 2 --repeat 10 \\
        --out docs/benchmarks_threads.md
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.abspath(os.path.join(HERE, "..", "..", "..", "shared", "data"))

MESH_FILTERS = [  # (numpy method, pymeshlab filter)
    ("high_order", "apply_coord_high_order_normal_denoising"),
    ("normals_only", "apply_normal_high_order_filtering"),
    ("laplacian", "apply_coord_laplacian_normal_denoising"),
    ("tv", "apply_coord_tv_normal_denoising"),
    ("bilateral", "apply_coord_bilateral_normal_denoising"),
    ("l0", "apply_coord_l0_denoising"),
]
CLOUD_FILTERS = [("sparsify", "generate_cut_pursuit_sparsification"), ("octree", "generate_octree_sparsification")]
INPUTS = {"small": ("fandisk", "stanford-bunny"), "large": ("rabbit", "stanford-dragon-points")}

CHILD = r'''
import json, os, sys, time
import numpy as np
sys.path.insert(0, sys.argv[1])
import load
door, name, method, flt, repeat, order, pairing = sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5], int(sys.argv[6]), sys.argv[7], sys.argv[8]
min_seconds = float(sys.argv[9])
V, F = load.load(name)
if F is None:
    F = np.zeros((0, 3), np.int32)
cloud = len(F) == 0
if door == "numpy":
    import meshfilters as mf
    def call():
        if method == "sparsify": mf.sparsify(V)
        elif method == "octree": mf.octree(V)
        else: mf.denoise(V, F, method)
else:
    if order == "pymeshlab-first":
        import pymeshlab
        from meshfilters import pymeshlab_plugin
    else:
        from meshfilters import pymeshlab_plugin
        import pymeshlab
    assert pymeshlab_plugin.load(fallback=False) == "plugin"
    ms = pymeshlab.MeshSet()
    mesh = pymeshlab.Mesh(V) if cloud else pymeshlab.Mesh(V, F.astype(np.int32))
    def call():
        ms.clear()
        ms.add_mesh(mesh)
        t = time.perf_counter()
        getattr(ms, flt)()
        return time.perf_counter() - t
def timed():
    t = time.perf_counter()
    inner = call()
    return inner if inner is not None else time.perf_counter() - t
if pairing == "separate":
    times = [timed() for i in range(repeat + 1)][1:]
    print(json.dumps(times))
    sys.exit(0)
# interleaved: one thread = the ceiling of the process's one OpenMP runtime set to 1
import ctypes
gomp = sorted({l.split()[-1] for l in open("/proc/self/maps") if "libgomp" in l.split()[-1]})
assert len(gomp) == 1, f"expected one OpenMP runtime in the process, found {gomp}"
omp = ctypes.CDLL(gomp[0])
procs = omp.omp_get_max_threads()
def set_ceiling(n):
    omp.omp_set_num_threads(n)
    if door == "numpy":  # the core reads the same ceiling
        from meshfilters import _core
        assert _core.max_threads() <= n, (n, _core.max_threads())
times = {1: [], 0: []}
i = 0
# at least `repeat` calls of each kind, and more for short calls until each kind has taken
# min_seconds: under load a 20 ms call loses 0-30 ms to the scheduler, at random
while i <= repeat or (min(sum(times[1]), sum(times[0])) < min_seconds and i <= 500):
    i += 1
    for t in ((1, 0) if i % 2 == 0 else (0, 1)):
        set_ceiling(1 if t == 1 else procs)
        s = timed()
        if i > 1: times[t].append(s)
set_ceiling(procs)
print(json.dumps({"1": times[1], "0": times[0]}))
'''


def start_load(n: int) -> list[subprocess.Popen]:
    return [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(n)]


def stop_load(procs: list[subprocess.Popen]) -> None:
    for p in procs:
        p.terminate()
    for p in procs:
        p.wait()


def run(door, name, method, flt, threads, repeat, order, timeout, pairing="separate", min_seconds=0.0):
    """The child's timings: a list (separate: the calls of one configuration) or, interleaved
    (threads=None), {1: list, 0: list}; an error or timeout as a string."""
    env = {k: v for k, v in os.environ.items() if k != "OMP_NUM_THREADS"}
    env["OPENBLAS_NUM_THREADS"] = "1"
    if threads == 1:
        env["OMP_NUM_THREADS"] = "1"
    try:
        out = subprocess.run([sys.executable, "-P", "-c", CHILD, DATA, door, name, method, flt, str(repeat), order,
                              pairing, str(min_seconds)], env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return "timeout"
    if out.returncode != 0:
        return "error: " + (out.stderr.strip().splitlines() or ["?"])[-1][:80]
    got = json.loads(out.stdout.strip().splitlines()[-1])
    return {int(k): v for k, v in got.items()} if isinstance(got, dict) else got


def measure(door, name, method, flt, args) -> dict:
    if args.pairing == "separate":
        return {t: run(door, name, method, flt, t, args.repeat, args.order, args.timeout) for t in (1, 0)}
    got = run(door, name, method, flt, None, args.repeat, args.order, args.timeout, "interleaved",
              args.min_seconds)
    return got if isinstance(got, dict) else {1: got, 0: got}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--background-load", type=int, default=2, help="CPU-bound processes for the loaded rows")
    ap.add_argument("--repeat", type=int, default=10, help="timed calls per configuration (after one warm-up)")
    ap.add_argument("--sizes", default="small,large")
    ap.add_argument("--doors", default="numpy,pymeshlab")
    ap.add_argument("--filters", default="", help="comma-separated subset of the numpy method names")
    ap.add_argument("--states", default="idle,loaded")
    ap.add_argument("--order", default="pymeshlab-first", help="pymeshlab-first or meshfilters-first (pymeshlab door)")
    ap.add_argument("--pairing", choices=("interleaved", "separate"), default="interleaved",
                    help="both kinds of call in turn in one process (default) or a process per configuration")
    ap.add_argument("--min-seconds", type=float, default=3.0,
                    help="interleaved: more calls than --repeat until each kind has taken this long (at most 500)")
    ap.add_argument("--timeout", type=float, default=1800)
    ap.add_argument("--out", default="")
    ap.add_argument("--json", default="", help="also write every call's seconds here")
    args = ap.parse_args()
    wanted = set(filter(None, args.filters.split(",")))
    rows = []
    load_procs: list[subprocess.Popen] = []
    try:
        for state in args.states.split(","):
            if state == "loaded":
                load_procs = start_load(args.background_load)
                time.sleep(1)
            for size in args.sizes.split(","):
                mesh, cloud = INPUTS[size]
                for method, flt in MESH_FILTERS + CLOUD_FILTERS:
                    if wanted and method not in wanted:
                        continue
                    name = cloud if (method, flt) in CLOUD_FILTERS else mesh
                    for door in args.doors.split(","):
                        res = measure(door, name, method, flt, args)
                        row = dict(state=state, name=name, method=method, door=door, res=res,
                                   paired=args.pairing == "interleaved")
                        rows.append(row)
                        print(format_row(row), flush=True)
            if load_procs:
                stop_load(load_procs)
                load_procs = []
    finally:
        stop_load(load_procs)
    text = report(rows, args)
    print(text)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f)
    return 0


def stats(r):
    if isinstance(r, str):
        return None
    return statistics.median(r), max(r)


def format_row(row) -> str:
    one, dflt = stats(row["res"][1]), stats(row["res"][0])
    if one is None or dflt is None:
        return f"| {row['state']} | {row['name']} | {row['method']} | {row['door']} | | {row['res'][1]} | {row['res'][0]} | | | |"
    a, b = row["res"][1], row["res"][0]
    # interleaved: the k-th calls of both kinds ran side by side, so their ratio cancels the load's drift
    pair = f"{statistics.median(y / x for x, y in zip(a, b)):.2f}" if row.get("paired") else ""
    return (f"| {row['state']} | {row['name']} | {row['method']} | {row['door']} | {len(a)} | "
            f"{one[0]:.3f} / {one[1]:.3f} | {dflt[0]:.3f} / {dflt[1]:.3f} | {dflt[0] / one[0]:.2f} | {dflt[1] / one[1]:.2f} "
            f"| {pair} |")


def report(rows, args) -> str:
    head = ("| state | input | filter | door | calls | 1 thread: median / worst s | default: median / worst s | "
            "median ratio | worst ratio | median of pair ratios |\n|---|---|---|---|---:|---:|---:|---:|---:|---:|\n")
    pairing = ("interleaved in one process (1 thread = omp_set_num_threads(1))" if args.pairing == "interleaved"
               else "a process per configuration (1 thread = OMP_NUM_THREADS=1)")
    more = f", more until each kind took {args.min_seconds:g} s" if args.pairing == "interleaved" else ""
    return (f"Calls per configuration: {args.repeat}{more} (after one warm-up), {pairing}; "
            f"loaded = {args.background_load} "
            f"CPU-bound processes started by the script; pymeshlab door: {args.order}; "
            f"{os.cpu_count()} processors.\n\n" + head + "\n".join(format_row(r) for r in rows) + "\n")


if __name__ == "__main__":
    sys.exit(main())
