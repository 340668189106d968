#!/usr/bin/env python3
"""Benchmark of meshfilters.sparsify (weighted-l0 Cut Pursuit) against its peers.

    python3 scripts/bench/bench_sparsify.py                  # the dragon to ~16,000 points, all rows
    python3 scripts/bench/bench_sparsify.py --no-peers       # without the pycut-pursuit venv
    python3 scripts/bench/bench_sparsify.py --quick          # smoke run: the bunny to ~8,000, 1 repeat
    python3 scripts/bench/bench_sparsify.py --ours-only --alpha 3.2   # one configuration, ours only

Rows, all on the same input (../shared/data/stanford-dragon-points, 435,545 points) and at
about the same output size:
- ours: alpha found by a short bisection on log(alpha) (each solve from scratch), then at that
  alpha mf.sparsify with threads=1 and threads=2, best of --repeat, graph and Cut Pursuit
  times as the library reports them;
- Open3D voxel_down_sample and pymeshlab meshing_decimation_clustering, their size parameter
  bisected to the same count; only the filter call is timed;
- pycut-pursuit cp_d0_dist (and cut-pursuit-py, when installed) on OUR graph with OUR energy,
  run in a separate NumPy<2 venv (made by scripts/bench/bench_peers_env.sh) through a subprocess;
  arrays go through .npy files in a temporary folder; only the solver call is timed.

J0 of every row is computed here by one function (energy_j0) from the labels alone: part
means, data term 1/2 sum |x/s - mean|^2 and alpha * sum of w_n = s^2 w over cut edges of the
kNN graph, s the mean kNN edge length (the normalised units of mf.sparsify). For the voxel grid
and the clustering the labels are "nearest output point". RMS = sqrt(mean |x - rep(x)|^2) over
the input points, rep = the point's part mean (cut pursuit) or its nearest output point (the
others), divided by the median distance from a point to its nearest other point.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from common import timed_best  # noqa: E402  (beside this script)

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT.parent / "shared" / "data"
TARGET_SECONDS = 2.0


# --------------------------------------------------------------------------------------------
# The peer worker: runs inside the NumPy<2 venv, imports nothing but numpy and the peers.
# --------------------------------------------------------------------------------------------

def peer_worker(folder: str) -> int:
    """Runs the jobs of FOLDER/job.json; writes FOLDER/result.json and labels_KEY_I.npy."""
    import importlib.metadata as md
    d = Path(folder)
    job = json.loads((d / "job.json").read_text())
    out = {}
    P = np.load(d / "P.npy")
    first_edge, adj = np.load(d / "first_edge.npy"), np.load(d / "adj.npy")
    solvers = {}
    try:
        from pycut_pursuit.cp_d0_dist import cp_d0_dist
    except Exception as e:  # noqa: BLE001 - reported, not fatal
        solvers["pycut"] = f"not installed ({type(e).__name__}: {e})"
    else:
        Y = np.asfortranarray(P.T)            # D x V, column-major, as the wrapper asks
        base = np.load(d / "w_pycut.npy")     # 2 s^4 w: F = sum |y - x|^2 + sum w' [cut]

        def pycut(alpha):
            comp, _, obj = cp_d0_dist(
                3, Y, first_edge, adj, edge_weights=alpha * base, cp_it_max=job["cp_it_max"],
                cp_dif_tol=job["cp_dif_tol"], max_num_threads=job["threads"], verbose=False,
                compute_Obj=True)
            return comp, {"iterations": len(obj) - 1, "obj": float(obj[-1])}
        solvers["pycut"] = (pycut, md.version("pycut-pursuit"))
    try:
        from cut_pursuit_py import perform_cut_pursuit
    except Exception as e:  # noqa: BLE001
        solvers["cpp"] = f"not installed ({type(e).__name__}: {e})"
    else:
        # float32 only; Eu must be sorted (it builds the forward star from it); the same
        # Cp_d0_dist class as pycut-pursuit (loss without 1/2). Its reg_strength is passed as
        # homo_edge_weight, which the C++ ignores once per-edge weights are given (measured:
        # reg 1 and 7 give the same output), so alpha goes into the weights.
        X = np.ascontiguousarray(P / job["scale"], dtype=np.float32)
        eu = np.repeat(np.arange(len(P), dtype=np.uint32), np.diff(first_edge))
        ev = adj.astype(np.uint32)
        wn2 = 2.0 * np.load(d / "wn.npy")   # 2 s^2 w, for the normalised coordinates

        def cpp(alpha):
            w32 = (alpha * wn2).astype(np.float32)
            return np.asarray(perform_cut_pursuit(1.0, 3, X, w32, eu, ev, False)), {}
        solvers["cpp"] = (cpp, md.version("cut-pursuit-py"))

    for run in job["runs"]:
        key, solver = run["key"], solvers[run["solver"]]
        if isinstance(solver, str):
            out[key] = {"error": solver}
            continue
        fn, version = solver
        alpha, trail = run["alpha"], []
        if run.get("target"):
            def count_of(a):
                n = len(np.unique(fn(a)[0]))
                trail.append([a, n])
                return n
            alpha = search(count_of, run["target"], alpha, alpha * 1.15, job["tolerance"], 10)[0]
        seconds, cpu = [], []
        for i in range(job["repeat"]):
            t, c = time.perf_counter(), time.process_time()
            comp, info = fn(alpha)
            seconds.append(time.perf_counter() - t)
            cpu.append(time.process_time() - c)
            np.save(d / f"labels_{key}_{i}.npy", np.asarray(comp).astype(np.int32))
        out[key] = {"version": version, "seconds": seconds, "cpu": cpu, "alpha": alpha,
                    "trail": trail, **info}
    (d / "result.json").write_text(json.dumps(out))
    return 0


# --------------------------------------------------------------------------------------------
# The main process (the project's environment).
# --------------------------------------------------------------------------------------------

def peers_python(explicit: str | None) -> Path:
    if explicit:
        return Path(explicit)
    venv = os.environ.get("MESHFILTERS_PEERS_VENV")
    if not venv:
        cache = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        venv = os.path.join(cache, "meshfilters", "peers-venv")
    return Path(venv) / "bin" / "python"


def labels_from_any(labels) -> np.ndarray:
    """Labels renumbered to 0..C-1 (parts that the peers left empty are dropped)."""
    _, inv = np.unique(np.asarray(labels), return_inverse=True)
    return inv.ravel().astype(np.int64)


def energy_j0(P, edges, weights, scale, alpha, labels):
    """J0 in normalised units from labels alone, and the part means in original units.

    x = P / scale; f = part mean of x; J0 = 1/2 sum |f - x|^2 + alpha sum_{cut edges} s^2 w,
    w the kNN graph's weights in original units (1/|p-q|^2 with the guard).
    Returns (J0, data term, cut term, #parts, means (#C x d, original units)).
    """
    lab = labels_from_any(labels)
    C = int(lab.max()) + 1
    X = P / scale
    cnt = np.bincount(lab, minlength=C).astype(np.float64)
    M = np.stack([np.bincount(lab, X[:, j], C) for j in range(X.shape[1])], axis=1) / cnt[:, None]
    data = 0.5 * float(np.sum((X - M[lab]) ** 2))
    cut = float(np.sum(weights[lab[edges[:, 0]] != lab[edges[:, 1]]])) * scale * scale
    return data + alpha * cut, data, alpha * cut, C, M * scale


def rms_to(P, rep, median_nn):
    return float(np.sqrt(np.mean(np.sum((P - rep) ** 2, axis=1)))) / median_nn


def nearest_labels(P, Q):
    from scipy.spatial import cKDTree
    return cKDTree(Q).query(P, k=1, workers=2)[1]


def search(count_of, target, x0, x1, rel_tol, max_evals):
    """Find x with count_of(x) ~ target, count decreasing in x: secant steps on log-log with a
    bracket kept (falls back to bisection of log x). Returns (x, count, evaluations)."""
    evals = {}

    def f(x):
        if x not in evals:
            evals[x] = count_of(x)
        return evals[x]

    lo = hi = None  # lo: count > target, hi: count < target
    best = None
    for x in (x0, x1):
        n = f(x)
        if best is None or abs(n - target) < abs(best[1] - target):
            best = (x, n)
        if n >= target:
            lo = x if lo is None or x > lo else lo
        if n <= target:
            hi = x if hi is None or x < hi else hi
    while abs(best[1] - target) > rel_tol * target and len(evals) < max_evals:
        if lo is None:      # everything too coarse: smaller x
            x = min(evals) / 2
        elif hi is None:    # everything too fine: larger x
            x = max(evals) * 2
        else:
            a, b = lo, hi
            na, nb = evals[a], evals[b]
            if na > 0 and nb > 0 and na != nb:
                la, lb = np.log(a), np.log(b)
                t = (np.log(target) - np.log(na)) / (np.log(nb) - np.log(na))
                t = min(max(t, 0.1), 0.9)  # keep well inside the bracket
                x = float(np.exp(la + t * (lb - la)))
            else:
                x = float(np.sqrt(a * b))
            if x in evals:
                break
        n = f(x)
        if abs(n - target) < abs(best[1] - target):
            best = (x, n)
        if n >= target and (lo is None or x > lo):
            lo = x
        if n <= target and (hi is None or x < hi):
            hi = x
    return best[0], best[1], len(evals)


def version_of(dist):
    import importlib.metadata as md
    try:
        return md.version(dist)
    except md.PackageNotFoundError:
        return "?"


def fmt(x, spec):
    return "–" if x is None else format(x, spec)


def main() -> int:
    ap = argparse.ArgumentParser(
        description="Benchmark of weighted-l0 Cut Pursuit sparsification (meshfilters.sparsify) "
                    "against Open3D, pymeshlab and pycut-pursuit at the same output size.",
        epilog="Peers: bash scripts/bench/bench_peers_env.sh makes the NumPy<2 venv with pycut-pursuit; "
               "without it their rows say 'not installed'. Times are wall clock, best of "
               "--repeat; the machine's load is printed at start.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--data", default="stanford-dragon-points", help="data set in --data-dir")
    ap.add_argument("--data-dir", default=str(DATA), help="folder with load.py and the data")
    ap.add_argument("--target", type=int, default=16000, help="output points wanted")
    ap.add_argument("--tolerance", type=float, default=0.02, help="relative tolerance on the count")
    ap.add_argument("--alpha", type=float, default=None,
                    help="use this alpha instead of searching for --target")
    ap.add_argument("--repeat", type=int, default=3, help="timed runs per row (best is kept)")
    ap.add_argument("--threads", default="1,2",
                    help="comma-separated thread counts of our timed rows")
    ap.add_argument("--max-iterations", type=int, default=50)
    ap.add_argument("--k", type=int, default=8)
    ap.add_argument("--no-peers", action="store_true", help="skip pycut-pursuit and cut-pursuit-py")
    ap.add_argument("--no-cut-pursuit-py", action="store_true", help="skip cut-pursuit-py")
    ap.add_argument("--no-peer-same-count", action="store_true",
                    help="skip the pycut-pursuit row whose alpha is searched for our count")
    ap.add_argument("--ours-only", action="store_true",
                    help="only our rows (no Open3D, pymeshlab, peers)")
    ap.add_argument("--quick", action="store_true",
                    help="smoke run: stanford-bunny to ~8,000 points, 1 repeat")
    ap.add_argument("--peers-python", default=None,
                    help="python of the peers venv (when not given: $MESHFILTERS_PEERS_VENV/bin/python "
                         "or ${XDG_CACHE_HOME:-~/.cache}/meshfilters/peers-venv/bin/python)")
    ap.add_argument("--snapshot", action="store_true",
                    help="import a copy of the repository's meshfilters/ taken at start, so that "
                         "a rebuild of _core during the run cannot crash it")
    ap.add_argument("--peer-threads", type=int, default=2)
    ap.add_argument("--cp-it-max", type=int, default=30, help="pycut-pursuit cp_it_max")
    ap.add_argument("--cp-dif-tol", type=float, default=1e-3, help="pycut-pursuit cp_dif_tol")
    args = ap.parse_args()
    if args.quick:
        args.data, args.target, args.repeat = "stanford-bunny", 8000, 1
    if args.ours_only:
        args.no_peers = True

    import common

    snapshot = common.snapshot("mf-bench-snapshot-") if args.snapshot else None
    load = common.data_loader(args.data_dir)  # the shared data loader
    import meshfilters as mf
    from meshfilters import _core
    from scipy.spatial import cKDTree

    try:
        la = os.getloadavg()[0]
    except OSError:
        la = float("nan")
    P, _ = load.load(args.data)
    P = np.ascontiguousarray(P, dtype=np.float64)
    n = len(P)
    print(f"# sparsification benchmark: {args.data} ({n:,} points) to ~{args.target:,} points; "
          f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"numpy {np.__version__}, load average {la:.2f} at start; times: wall clock, best of "
          f"{args.repeat}")
    core = Path(_core.__file__)
    built = (time.strftime("%Y-%m-%d %H:%M", time.localtime(core.stat().st_mtime))
             if core.exists() else "?")
    print(f"# meshfilters {mf.__version__} from {Path(mf.__file__).parent}"
          f"{' (a snapshot of ' + str(ROOT / 'meshfilters') + ')' if snapshot else ''}, "
          f"{core.name} built {built}")
    if snapshot is not None:
        shutil.rmtree(snapshot, ignore_errors=True)  # the loaded module stays mapped

    # The graph both Cut Pursuits use, and the fidelity unit.
    g = _core.knn_graph(P, k=args.k)
    edges = np.asarray(g["edges"], dtype=np.int64)
    weights = np.asarray(g["weights"], dtype=np.float64)
    s = float(g["mean_edge_length"])
    d_nn = cKDTree(P).query(P, k=2, workers=2)[0][:, 1]
    median_nn = float(np.median(d_nn))
    print(f"# kNN graph k={args.k}: {len(edges):,} undirected edges, mean edge length s = {s:.6g}; "
          f"median nearest-neighbour distance {median_nn:.6g} (the RMS unit; "
          f"{int(np.sum(d_nn == 0)):,} points have a duplicate)")

    def ours(alpha, threads):
        return mf.sparsify(P, alpha=alpha, k=args.k, max_iterations=args.max_iterations,
                           threads=threads)

    # 1. alpha for the target count.
    if args.alpha is None:
        t0 = time.perf_counter()
        counts = {}

        def count_of(a):
            r = ours(a, 2)
            counts[a] = len(r.points)
            return len(r.points)
        # first guess: the count falls roughly like alpha^-0.7 (measured on the dragon and bunny)
        a0 = 1.0
        n0 = count_of(a0)
        a1 = a0 * (n0 / args.target) ** (1 / 0.7)
        alpha, count, solves = search(count_of, args.target, a0, a1, args.tolerance, 10)
        trail = ", ".join(f"{a:.4g}->{counts[a]:,}" for a in counts)
        print(f"# alpha search: alpha = {alpha:.5g} gives {count:,} points after {solves} solves "
              f"({time.perf_counter() - t0:.1f} s; alpha->points: {trail})")
    else:
        alpha = args.alpha
        print(f"# alpha = {alpha:.5g} given (no search)")

    rows = []   # method, threads, points, graph s, solve s, total s, J0, RMS
    notes = []

    # 2. ours at that alpha, 1 and 2 threads.
    thread_list = [int(x) for x in args.threads.split(",") if x.strip()]
    res = {}
    for threads in thread_list:
        best = None
        for _ in range(args.repeat):
            t, c = time.perf_counter(), time.process_time()
            r = ours(alpha, threads)
            wall, cpu = time.perf_counter() - t, time.process_time() - c
            if best is None or wall < best[0]:
                best = (wall, r, cpu)
        res[threads] = best
    tmain = 2 if 2 in res else thread_list[-1]
    r = res[tmain][1]
    if r.scale != s:
        notes.append(f"WARNING: sparsify's scale {r.scale!r} differs from knn_graph's {s!r}")
    same = all(np.array_equal(res[x][1].labels, r.labels) for x in res)
    j_ours, data, cut, C, M = energy_j0(P, edges, weights, s, alpha, r.labels)
    rel = abs(j_ours - r.energy[-1]) / max(abs(j_ours), 1e-300)
    rms_ours = rms_to(P, M[labels_from_any(r.labels)], median_nn)
    rms_ours_nearest = rms_to(P, M[nearest_labels(P, M)], median_nn)
    for threads in thread_list:
        wall, rr, cpu = res[threads]
        rows.append([f"ours (meshfilters {mf.__version__})", str(threads), f"{len(rr.points):,}",
                     fmt(rr.seconds_graph, ".3f"), fmt(rr.seconds_solve, ".3f"), fmt(wall, ".3f"),
                     fmt(cpu, ".2f"),
                     fmt(j_ours, ".7g"), fmt(rms_ours, ".3f")])
    notes.append(f"ours: {r.iterations} iterations, converged={r.converged}; labels identical for "
                 f"threads {', '.join(map(str, thread_list))}: {same}; J0 recomputed here "
                 f"{j_ours:.9g} vs reported "
                 f"{r.energy[-1]:.9g} (relative difference {rel:.1e}); data {data:.6g} + cut {cut:.6g}; RMS with "
                 f"the nearest output point as representative (as for Open3D and pymeshlab) "
                 f"{rms_ours_nearest:.3f}")
    ours_total2 = res[2][0] if 2 in res else None

    # 3. Open3D and pymeshlab at the same count.
    target = len(r.points)
    if not args.ours_only:
        bbox_diag = float(np.linalg.norm(P.max(0) - P.min(0)))
        h0 = s * np.sqrt(n / target)
        try:
            import open3d as o3d
        except ImportError as e:
            rows.append(["Open3D voxel_down_sample", "", f"not installed ({e})", "", "", "", "", "", ""])
        else:
            pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(P))
            h, cnt, ev = search(lambda h: len(pcd.voxel_down_sample(h).points), target,
                                h0, 1.3 * h0, 0.005, 40)
            t, out = timed_best(lambda: pcd.voxel_down_sample(h), max(args.repeat, 3))
            Q = np.asarray(out.points)
            lab = nearest_labels(P, Q)
            j = energy_j0(P, edges, weights, s, alpha, lab)[0]
            rows.append([f"Open3D {o3d.__version__} voxel_down_sample", "", f"{len(Q):,}",
                         "", "", fmt(t, ".3f"), "", fmt(j, ".7g"),
                         fmt(rms_to(P, Q[lab], median_nn), ".3f")])
            # each point's own voxel, binned as Open3D bins (origin min_bound - h/2)
            key = np.floor((P - (P.min(0) - h / 2)) / h).astype(np.int64)
            own = np.unique(key, axis=0, return_inverse=True)[1].ravel()
            _, _, _, n_own, M_own = energy_j0(P, edges, weights, s, alpha, own)
            notes.append(f"Open3D: voxel_size = {h:.6g} ({h / s:.3f} s) after {ev} trials; RMS "
                         f"with each point's own voxel centroid as representative (re-binned "
                         f"here: {n_own:,} voxels) {rms_to(P, M_own[own], median_nn):.3f}")
        try:
            import pymeshlab
        except ImportError as e:
            rows.append(["pymeshlab meshing_decimation_clustering", "", f"not installed ({e})",
                         "", "", "", "", "", ""])
        else:
            def cluster(pct):
                ms = pymeshlab.MeshSet()
                ms.add_mesh(pymeshlab.Mesh(P))
                t = time.perf_counter()
                ms.meshing_decimation_clustering(threshold=pymeshlab.PercentageValue(pct))
                dt = time.perf_counter() - t
                return dt, np.array(ms.current_mesh().vertex_matrix())
            p0 = 100 * h0 / bbox_diag
            pct, cnt, ev = search(lambda p: len(cluster(p)[1]), target, p0, 1.3 * p0, 0.005, 40)
            t = min(cluster(pct)[0] for _ in range(max(args.repeat, 3)))
            Q = cluster(pct)[1]
            lab = nearest_labels(P, Q)
            j = energy_j0(P, edges, weights, s, alpha, lab)[0]
            rows.append([f"pymeshlab {version_of('pymeshlab')} meshing_decimation_clustering", "",
                         f"{len(Q):,}", "", "", fmt(t, ".3f"), "", fmt(j, ".7g"),
                         fmt(rms_to(P, Q[lab], median_nn), ".3f")])
            notes.append(f"pymeshlab: threshold = {pct:.5g} % of the bounding-box diagonal "
                         f"after {ev} trials")

    # 4. The Cut Pursuit peers on our graph and energy.
    j_pycut = None
    runs = [{"key": "pycut", "solver": "pycut", "alpha": alpha,
             "label": "pycut-pursuit cp_d0_dist", "threads": str(args.peer_threads)}]
    if not args.no_peer_same_count:
        runs.append({"key": "pycut_count", "solver": "pycut", "alpha": alpha, "target": target,
                     "label": "pycut-pursuit cp_d0_dist, alpha for the same count",
                     "threads": str(args.peer_threads)})
    if not args.no_cut_pursuit_py:
        runs.append({"key": "cpp", "solver": "cpp", "alpha": alpha, "label": "cut-pursuit-py",
                     "threads": "1"})
    if not args.no_peers:
        py = peers_python(args.peers_python)
        got, why = {}, None
        if not py.exists():
            why = f"not installed (no {py}; run bash scripts/bench/bench_peers_env.sh)"
        else:
            tmp = Path(tempfile.mkdtemp(prefix="mf-bench-peers-"))
            try:
                # forward star: our edges are u < v, each undirected edge once; sort by u
                order = np.argsort(edges[:, 0], kind="stable")
                E = edges[order]
                first_edge = np.zeros(n + 1, dtype=np.int32)
                np.cumsum(np.bincount(E[:, 0], minlength=n), out=first_edge[1:])
                np.save(tmp / "P.npy", P)
                np.save(tmp / "first_edge.npy", first_edge)
                np.save(tmp / "adj.npy", E[:, 1].astype(np.int32))
                # original units: s^2 J0 = 1/2 sum |f - x|^2 + alpha s^4 sum w [cut]; its loss is
                # sum |y - x|^2 (no 1/2), so its edge weights are 2 alpha s^4 w (alpha applied there)
                np.save(tmp / "w_pycut.npy", np.ascontiguousarray(2 * s ** 4 * weights[order]))
                np.save(tmp / "wn.npy", np.ascontiguousarray(s * s * weights[order]))
                job = {"repeat": args.repeat, "threads": args.peer_threads, "scale": s,
                       "cp_it_max": args.cp_it_max, "cp_dif_tol": args.cp_dif_tol,
                       "tolerance": args.tolerance,
                       "runs": [{k: r[k] for k in ("key", "solver", "alpha", "target") if k in r}
                                for r in runs]}
                (tmp / "job.json").write_text(json.dumps(job))
                env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
                p = subprocess.run([str(py), str(Path(__file__).resolve()), "--peer-worker", str(tmp)],
                                   env=env, capture_output=True, text=True)
                if p.returncode != 0 or not (tmp / "result.json").exists():
                    last = (p.stderr.strip().splitlines() or ["?"])[-1]
                    why = f"failed (exit {p.returncode}: {last})"
                else:
                    got = json.loads((tmp / "result.json").read_text())
                    for key, info in got.items():
                        if "error" not in info:
                            info["labels"] = [np.load(tmp / f"labels_{key}_{i}.npy")
                                              for i in range(args.repeat)]
            finally:
                shutil.rmtree(tmp, ignore_errors=True)
        for run in runs:
            info = got.get(run["key"])
            if why or info is None or "error" in info:
                msg = why or (info or {}).get("error", "not run")
                rows.append([run["label"], run["threads"], msg, "", "", "", "", "", ""])
                continue
            a = info["alpha"]
            Js = [energy_j0(P, edges, weights, s, a, lab) for lab in info["labels"]]
            ib = int(np.argmin(info["seconds"]))
            j, _, _, Cp, Mp = Js[ib]
            lab = labels_from_any(info["labels"][ib])
            t_best = min(info["seconds"])
            same_alpha = "target" not in run
            rows.append([f"{run['label']} ({info['version']})" if same_alpha else
                         f"pycut-pursuit cp_d0_dist ({info['version']}) at alpha = {a:.5g}",
                         run["threads"], f"{Cp:,}", "", fmt(t_best, ".3f"), fmt(t_best, ".3f"),
                         fmt(info["cpu"][ib], ".2f"),
                         fmt(j, ".7g") + ("" if same_alpha else " (at its alpha)"),
                         fmt(rms_to(P, Mp[lab], median_nn), ".3f")])
            spread = sorted({round(x[0], 6) for x in Js})
            extra = ""
            if "iterations" in info:
                extra = (f"; {info['iterations']} iterations; its own final objective / (2 s^2) = "
                         f"{info['obj'] / (2 * s * s):.9g}")
            if run["key"] == "pycut":
                j_pycut = min(x[0] for x in Js)
            if info["trail"]:
                extra += ("; alpha search " + ", ".join(f"{x:.4g}->{m:,}" for x, m in info["trail"])
                          + f" ({len(info['trail'])} solves)")
            notes.append(f"{run['label']}: J0 over the {len(Js)} timed runs "
                         f"{'identical' if len(spread) == 1 else f'from {spread[0]:.7g} to {spread[-1]:.7g}'}"
                         f"{extra}")
        if got.get("pycut") and "error" not in got["pycut"]:
            notes.append(f"pycut-pursuit settings: cp_it_max={args.cp_it_max}, cp_dif_tol="
                         f"{args.cp_dif_tol:g}, max_num_threads={args.peer_threads}, the rest "
                         f"default (K=2, split_iter_num=2, balance_parallel_split=True)")

    # 5. The table.
    head = ["method", "threads", "points", "graph s", "cut pursuit s", "total s", "CPU s", "J0",
            "RMS / median NN"]
    print()
    print("| " + " | ".join(head) + " |")
    print("|---" + "|---:" * (len(head) - 1) + "|")
    for row in rows:
        print("| " + " | ".join(row) + " |")
    print()
    print(f"alpha = {alpha:.5g} (normalised units: coordinates / s, w_n = s^2 / max(d^2, (0.01 s)^2)); "
          f"J0 of every row from its labels by one function (Open3D, pymeshlab: nearest-output-"
          f"point partition); peers timed on the solver call alone, on our graph.")
    for note in notes:
        print(f"- {note}")
    print()
    if ours_total2 is None:
        print("TARGET not checked: no 2-thread run (--threads)")
        return 0
    time_ok = ours_total2 < TARGET_SECONDS
    if j_pycut is None:
        verdict = "energy not compared (pycut-pursuit not run)"
        met = False
    else:
        e_ok = j_ours <= j_pycut
        verdict = (f"energy {j_ours:.7g} {'<=' if e_ok else '>'} pycut-pursuit's {j_pycut:.7g} "
                   f"({100 * (j_ours - j_pycut) / j_pycut:+.2f} %): {'yes' if e_ok else 'no'}")
        met = time_ok and e_ok
    print(f"TARGET {'MET' if met else 'NOT MET'}: ours with 2 threads {ours_total2:.3f} s "
          f"{'<' if time_ok else '>='} {TARGET_SECONDS:g} s: {'yes' if time_ok else 'no'}; {verdict}")
    return 0


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--peer-worker":
        sys.exit(peer_worker(sys.argv[2]))
    sys.exit(main())
