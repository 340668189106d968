"""Every denoiser at its defaults (automatic parameters) on meshes nobody tuned it for, beside
pymeshlab's Taubin and two-step smoothing at their defaults and at the best of a grid.

    nice -n 5 python3 scripts/bench/bench_denoise_auto.py [--only peers|peer-defaults|ours|grid|pictures|table|recover]
                                                            [--cache FILE] [--cases SUBSTR,...]
                                                            [--methods high_order,laplacian]

Cases: the 14 third-party noisy/clean pairs of ../shared/data, and synthetic noise on block,
fandisk, part-lp, joint and bunny-gmnf: Gaussian in random directions of 0.1, 0.2, 0.3, 0.5 and
0.7 x the mean edge length (seed 1), and impulsive noise (10 % of the vertices moved along
their normals by N(0, (1.0 h)^2), seed 1). Results are cached per (case, method) in a JSON file,
so an interrupted run resumes; `--only table` prints the markdown of docs/benchmarks_denoise_auto.md
from the cache. Metrics against the clean mesh (same connectivity): mean angle between face
normals (degrees), MSAE (radians^2), E_v,2 over the clean mean edge, foldovers (faces turned by
more than 90 degrees). normals_only is scored on its filtered normals (no vertex update).
"""
from __future__ import annotations

import argparse
import itertools
import json
import os
import sys
import time

import numpy as np

import meshfilters as mf
from auto_common import (CAD, PAIRS, TUNING_PAIRS, TUNING_SYNTHETIC, angle_errors, face_normals, mesh, opposed_faces,
                         synthetic)

OURS = ["high_order", "laplacian", "tv", "bilateral", "l0", "normals_only"]
SYNTH_MESHES = ["block", "fandisk", "part-lp", "joint", "bunny-gmnf"]
SYNTH = [("random", s) for s in (0.1, 0.2, 0.3, 0.5, 0.7)] + [("impulsive", 1.0)]
# Peer grids, coarsened from the (Taubin 1-50 steps; two-step 1-10 x 1-20 x 1-20) to fit
# the session: the best point of each is searched by mean angle error.
TAUBIN_GRID = {"stepsmoothnum": [1, 2, 3, 5, 8, 12, 20, 30, 50]}
TWO_STEP_GRID = {"stepsmoothnum": [1, 3, 10], "stepnormalnum": [2, 8, 20], "stepfitnum": [2, 8],
                 "normalthr": [60.0]}
TWO_STEP_THRESHOLDS = [30.0, 45.0, 75.0]  # tried at the best point of the grid above
# w-HO's own grid (its best setting on each case, for "within 10 % of w-HO's best").
WHO_GRID = {"alpha": [3, 4, 6, 10], "r_p": [1, 3], "dynamic_weights": [True, False]}


def cases(select=None):
    out = []
    for n, c in PAIRS:
        out.append({"name": n, "noisy": n, "clean": c, "cad": c in CAD, "tuned": n in TUNING_PAIRS})
    for m in SYNTH_MESHES:
        for kind, lvl in SYNTH:
            out.append({"name": f"{m} {kind} {lvl}", "clean": m, "kind": kind, "level": lvl, "cad": m in CAD,
                        "tuned": m in TUNING_SYNTHETIC})
    if select:
        out = [c for c in out if any(s in c["name"] for s in select)]
    return out


def load_case(c):
    V, F = mesh(c["clean"])
    if "noisy" in c:
        Vn, Fn = mesh(c["noisy"])
        assert np.array_equal(F, Fn)
    else:
        Vn = synthetic(V, F, c["kind"], c["level"], 1)
    return Vn, V, F


_clean_folds_of: dict = {}


def clean_folds(V, F):
    """opposed_faces of the clean mesh, made once per case (metrics runs a few dozen times on it)."""
    if _clean_folds_of.get("V") is not V:
        _clean_folds_of.update(V=V, mask=opposed_faces(V, F))
    return _clean_folds_of["mask"]


def metrics(X, V, F, normals=None):
    if normals is not None:  # normals_only: the filtered normals against the clean ones
        cn = face_normals(V, F)
        a = np.arctan2(np.linalg.norm(np.cross(normals, cn), axis=1), (normals * cn).sum(1))
        return {"mean_angle": float(np.degrees(a).mean()), "msae": float((a ** 2).mean()), "ev2": None,
                "foldovers": int((a > np.pi / 2).sum()),
                "foldovers_elsewhere": int(((a > np.pi / 2) & ~clean_folds(V, F)).sum())}
    e = mf.denoising_error(X, F, V, F)
    # Foldovers where the clean mesh itself is not folded (opposed_faces), and folds of the result
    # itself (its faces against their neighbours), which a user sees without any reference.
    elsewhere = int(((angle_errors(X, V, F) > 90) & ~clean_folds(V, F)).sum())
    return {"mean_angle": e["mean_angle_deg"], "msae": e["msae"], "ev2": e["ev2_relative"], "foldovers": e["foldovers"],
            "foldovers_elsewhere": elsewhere, "self_folds": int(opposed_faces(X, F).sum())}


def run_peer(kind, Vn, F, params):
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(Vn, F.astype(np.int32)))
    name = {"two_steps": "apply_coord_two_steps_smoothing", "taubin": "apply_coord_taubin_smoothing"}[kind]
    getattr(ms, name)(**params)
    m = ms.current_mesh()
    assert np.array_equal(m.face_matrix(), F), "the peer changed the connectivity"
    return m.vertex_matrix()


def grid_points(grid):
    """Every point of a grid {name: [values]}, as parameter dicts (the last name varies fastest)."""
    return [dict(zip(grid, values)) for values in itertools.product(*grid.values())]


def best_of(fn, grid):
    best = None
    for p in grid_points(grid):
        m = fn(p)
        if best is None or m["mean_angle"] < best["mean_angle"]:
            best = {**m, "params": p}
    return best


def peers(c, Vn, V, F, grids=True):
    out = {}
    out["taubin default"] = metrics(run_peer("taubin", Vn, F, {}), V, F)
    out["two-step default"] = metrics(run_peer("two_steps", Vn, F, {}), V, F)
    if not grids:
        return out
    out["taubin best"] = best_of(lambda p: metrics(run_peer("taubin", Vn, F, p), V, F), TAUBIN_GRID)
    b = best_of(lambda p: metrics(run_peer("two_steps", Vn, F, p), V, F), TWO_STEP_GRID)
    g = {k: [v] for k, v in b["params"].items()}
    g["normalthr"] = TWO_STEP_THRESHOLDS
    b2 = best_of(lambda p: metrics(run_peer("two_steps", Vn, F, p), V, F), g)
    out["two-step best"] = b2 if b2["mean_angle"] < b["mean_angle"] else b
    return out


def ours(c, Vn, V, F, methods=OURS, out=None):
    """Every denoiser (or `methods`) with no parameter named: its automatic values
    (docs/denoising_auto.md); updates `out` when given (the other methods' cached rows stay)."""
    out = {} if out is None else out
    for m in methods:
        t = time.perf_counter()
        r = mf.denoise(Vn, F, m, threads=1)
        res = metrics(r.V, V, F, r.normals if m == "normals_only" else None)
        res["seconds"] = time.perf_counter() - t
        chosen = {k: float(v) for k, v in (kv.split("=") for kv in (r.auto_parameters or "").split())}
        res["chosen"] = {**chosen, "noise_estimate": r.noise_estimate}
        out[m] = res
    return out


def who_grid(c, Vn, V, F):
    return {"high_order best": best_of(lambda p: metrics(mf.denoise(Vn, F, "high_order", threads=1, **p).V, V, F),
                                       WHO_GRID)}


def save(cache, path):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(cache, f, indent=1, default=float)
    os.replace(tmp, path)


def fmt(x, d=2):
    return "" if x is None else f"{x:.{d}f}"


def table(cache, allcases):
    lines = []
    w = lines.append
    w("| case | tuned | noise est. | noisy | " + " | ".join(OURS) + " | Taubin def. | two-step def. | Taubin best | "
      "two-step best | w-HO best | w-HO folds | clean folded | w-HO folds elsewhere | w-HO self-folds |")
    w("|---|---|---:|---:|" + "---:|" * (len(OURS) + 9))
    score = {"taubin default": [0, 0], "two-step default": [0, 0], "peer best 0.6/1.0": [0, 0], "who best 10%": [0, 0],
             "folds 0": [0, 0], "folds 0 where the clean mesh is not folded": [0, 0]}
    # Cases each criterion can be judged on (the grids were not run everywhere).
    judged = {key: [0, 0] for key in score}
    for c in allcases:
        r = cache.get(c["name"], {})
        if "ours" not in r or "peers" not in r:
            continue
        o, p = r["ours"], r["peers"]
        who = o["high_order"]["mean_angle"]
        best = r.get("grid", {}).get("high_order best")
        peer_best = min(p["taubin best"]["mean_angle"], p["two-step best"]["mean_angle"]) if "taubin best" in p else None
        k = 1 if c["tuned"] else 0
        for key, ok in (("taubin default", who < p["taubin default"]["mean_angle"]),
                        ("two-step default", who < p["two-step default"]["mean_angle"]),
                        ("peer best 0.6/1.0", peer_best is not None and who <= (0.6 if c["cad"] else 1.0) * peer_best),
                        ("who best 10%", best is not None and who <= 1.1 * best["mean_angle"]),
                        ("folds 0", o["high_order"]["foldovers"] == 0),
                        ("folds 0 where the clean mesh is not folded", o["high_order"].get("foldovers_elsewhere") == 0)):
            if key == "peer best 0.6/1.0" and peer_best is None or key == "who best 10%" and best is None:
                continue
            score[key][k] += int(ok)
            judged[key][k] += 1
        est = o["high_order"].get("chosen", {}).get("noise_estimate")
        cells = [fmt(o[m]["mean_angle"]) for m in OURS]
        w(f"| {c['name']}{' (CAD)' if c['cad'] else ''} | {'yes' if c['tuned'] else 'no'} | {fmt(est, 3)} | "
          f"{fmt(r['noisy']['mean_angle'])} | " + " | ".join(cells) +
          f" | {fmt(p['taubin default']['mean_angle'])} | {fmt(p['two-step default']['mean_angle'])} | "
          f"{fmt(p.get('taubin best', {}).get('mean_angle'))} | {fmt(p.get('two-step best', {}).get('mean_angle'))} | "
          f"{fmt(best['mean_angle']) if best else ''} | {o['high_order']['foldovers']} | {r.get('clean_folded', '')} | "
          f"{o['high_order'].get('foldovers_elsewhere', '')} | {o['high_order'].get('self_folds', '')} |")
    n_done = [sum(1 for c in allcases if "ours" in cache.get(c["name"], {}) and "peers" in cache[c["name"]]
                  and c["tuned"] == t) for t in (False, True)]
    summary = ["", f"Cases done: {n_done[0]} held out, {n_done[1]} tuned on.", "",
               "| w-HO at its defaults ... | held out | tuned on |", "|---|---:|---:|"]
    for key, (h, t) in score.items():
        summary.append(f"| {key} | {h} / {judged[key][0]} | {t} / {judged[key][1]} |")
    return "\n".join(lines + summary)


def metrics_table(cache, allcases):
    lines = ["| case | method | mean angle | MSAE e-3 | E_v,2 / h | foldovers | s | chosen |", "|---|---|---:|---:|---:|---:|---:|---|"]
    for c in allcases:
        r = cache.get(c["name"], {})
        for m, res in list(r.get("ours", {}).items()) + list(r.get("peers", {}).items()):
            ch = res.get("chosen") or res.get("params") or {}
            ch = ", ".join(f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}" for k, v in ch.items())
            lines.append(f"| {c['name']} | {m} | {fmt(res['mean_angle'])} | {fmt(res['msae'] * 1e3)} | "
                         f"{fmt(res['ev2'], 4)} | {res['foldovers']} | {fmt(res.get('seconds'), 1)} | {ch} |")
    return "\n".join(lines)


def pictures(c, Vn, V, F, folder):
    from meshfilters import render

    from auto_common import angle_errors

    who = mf.denoise(Vn, F, "high_order", threads=1).V
    tau = run_peer("taubin", Vn, F, {})
    clim = (0.0, 20.0)
    panels = [render.Panel(t, X, F, scalars=angle_errors(X, V, F), cell_scalars=True, clim=clim, cmap="inferno",
                           scalar_label="normal error (deg)")
              for t, X in (("noisy", Vn), ("w-HO defaults", who), ("Taubin defaults", tau))]
    panels.append(render.Panel("clean", V, F))  # its error is 0: plain shading shows the shape
    path = os.path.join(folder, f"denoise_auto_{c['name'].replace(' ', '_')}.png")
    render.grid(path, panels, columns=4, size=(340, 290))
    return path


def recover(doc, allcases):
    """The stages that do not depend on the rule (peers, peer-defaults, grid) read back from the
    tables of a committed docs/benchmarks_denoise_auto.md, for when their caches are gone (the peer
    grids take hours): the peers' rows of the metrics table, w-HO's grid best of the case table."""
    names = {c["name"] for c in allcases}
    cache, cols = {}, None
    for line in open(doc):
        cells = [x.strip() for x in line.strip().strip("|").split("|")]
        if cells[0] == "case":
            cols = cells
            continue
        name = cells[0].replace(" (CAD)", "")
        if cols is None or name not in names or len(cells) != len(cols):
            continue
        row = dict(zip(cols, cells))
        if "w-HO best" in row and row["w-HO best"]:
            cache.setdefault(name, {})["grid"] = {"high_order best": {"mean_angle": float(row["w-HO best"])}}
        if row.get("method") in ("taubin default", "two-step default", "taubin best", "two-step best"):
            params = dict(kv.split("=") for kv in row["chosen"].split(", ")) if row["chosen"] else {}
            cache.setdefault(name, {}).setdefault("peers", {})[row["method"]] = {
                "mean_angle": float(row["mean angle"]), "msae": float(row["MSAE e-3"]) * 1e-3,
                "ev2": float(row["E_v,2 / h"]), "foldovers": int(row["foldovers"]),
                "params": {k: float(v) if "." in v else int(v) for k, v in params.items()}}
    return cache


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", default="all")
    ap.add_argument("--cache", default="/tmp/bench_denoise_auto.json")
    ap.add_argument("--cases", default="")
    ap.add_argument("--doc", default="docs/benchmarks_denoise_auto.md", help="what --only recover reads")
    ap.add_argument("--pictures", default="docs/images")
    ap.add_argument("--methods", default=",".join(OURS), help="the stage `ours` for these denoisers only")
    a = ap.parse_args()
    select = [s for s in a.cases.split(",") if s]
    allcases = cases()
    if a.only == "recover":  # --cache FILE gets what --doc DOC has of the rule-independent stages
        save(recover(a.doc, allcases), a.cache)
        return 0
    if a.only == "table":  # --cache A,B,...: the stages' caches merged
        cache = {}
        for path in a.cache.split(","):
            for name, r in (json.load(open(path)) if os.path.exists(path) else {}).items():
                cache.setdefault(name, {}).update(r)
        print(table(cache, allcases))
        print()
        print(metrics_table(cache, allcases))
        return 0
    cache = json.load(open(a.cache)) if os.path.exists(a.cache) else {}
    for c in cases(select):
        r = cache.setdefault(c["name"], {})
        Vn, V, F = load_case(c)
        r.setdefault("noisy", metrics(Vn, V, F))
        r["clean_folded"] = int(clean_folds(V, F).sum())
        t = time.perf_counter()
        if a.only in ("all", "peers") and "peers" not in r:
            r["peers"] = peers(c, Vn, V, F)
        if a.only == "peer-defaults" and "peers" not in r:  # the grids take minutes a case
            r["peers"] = peers(c, Vn, V, F, grids=False)
        if a.only in ("all", "ours"):
            r["ours"] = ours(c, Vn, V, F, a.methods.split(","), r.get("ours"))
        if a.only in ("all", "grid") and "grid" not in r:
            r["grid"] = who_grid(c, Vn, V, F)
        if a.only in ("all", "pictures") and "noisy" in c:
            r["picture"] = pictures(c, Vn, V, F, a.pictures)
        save(cache, a.cache)
        print(f"{c['name']}: {time.perf_counter() - t:.0f} s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
