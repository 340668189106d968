"""How far w-HO's own parameter space reaches on the 14 noisy/clean pairs, against the targets of
the automatic-parameter checks (docs/benchmarks_denoise_auto.md): below pymeshlab's default
Taubin smoothing, and at most 0.6 x (CAD) / 1.0 x (smooth and organic) the mean angle error of the
peers' best grid setting. A target no setting of the wide grid below reaches cannot be met by any
rule that maps the noise estimate to w-HO's parameters.

    python3 scripts/bench/who_reach.py [--cache /tmp/who_reach.json] [--cases SUBSTR,...]

The grid (every point a full denoise, scored by the mean angle between result and clean face
normals, degrees): the folding-free update with alpha 2/3/4/6/10/20 x r_p 1/3 x dynamic weights
on/off x eta 0.03/0.1/0.3; the orthogonality update with alpha 3/6/10 x r_p 1/3 x dynamic
weights on/off x 5/20/50 steps; then the best three points again with 300 ALM iterations
instead of 100, and with r_p 0.5. The peers' values (their defaults and the best of their grids)
are read from docs/benchmarks_denoise_auto.md. Results are cached per case and point, so an
interrupted run resumes; a cache belongs to one build (its "defaults" row follows the rule).
"""
from __future__ import annotations

import argparse
import json
import os

import meshfilters as mf
from auto_common import CAD
from bench_denoise_auto import cases, grid_points, load_case, metrics, recover

FOLDING_FREE = {"alpha": [2, 3, 4, 6, 10, 20], "r_p": [1, 3], "dynamic_weights": [True, False],
                "eta": [0.03, 0.1, 0.3]}
ORTHOGONALITY = {"alpha": [3, 6, 10], "r_p": [1, 3], "dynamic_weights": [True, False],
                 "vertex_update": ["orthogonality"], "vertex_iterations": [5, 20, 50]}
REFINE = [{"max_iterations": 300}, {"r_p": 0.5}]  # applied to the three best points


def key(p):
    return json.dumps(p, sort_keys=True)


def run(cache, c, Vn, V, F, p):
    k = key(p)
    if k not in cache:
        r = mf.denoise(Vn, F, "high_order", **p)
        m = metrics(r.V, V, F)
        cache[k] = {"mean_angle": m["mean_angle"], "foldovers": m["foldovers"], "params": p}
    return cache[k]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cache", default="/tmp/who_reach.json")
    ap.add_argument("--cases", default="")
    ap.add_argument("--doc", default="docs/benchmarks_denoise_auto.md")
    a = ap.parse_args()
    pairs = [c for c in cases([s for s in a.cases.split(",") if s]) if "noisy" in c]
    peers = recover(a.doc, cases())
    cache = json.load(open(a.cache)) if os.path.exists(a.cache) else {}
    rows = []
    for c in pairs:
        Vn, V, F = load_case(c)
        cc = cache.setdefault(c["name"], {})
        defaults = run(cc, c, Vn, V, F, {})
        base = [run(cc, c, Vn, V, F, p) for p in grid_points(FOLDING_FREE) + grid_points(ORTHOGONALITY)]
        # The refinements of the base grid's three best points only, so that a rerun on the cache
        # runs and counts the same settings.
        best3 = sorted(base, key=lambda r: r["mean_angle"])[:3]
        refined = [run(cc, c, Vn, V, F, {**r["params"], **extra}) for r in best3 for extra in REFINE]
        with open(a.cache, "w") as f:
            json.dump(cache, f)
        settings = {key(r["params"]): r for r in [defaults] + base + refined}
        best = min((r for r in settings.values() if r["params"]), key=lambda r: r["mean_angle"])
        pe = peers.get(c["name"], {}).get("peers", {})
        taubin = pe["taubin default"]["mean_angle"]
        peer_best = min(pe["taubin best"]["mean_angle"], pe["two-step best"]["mean_angle"])
        factor = 0.6 if c["clean"] in CAD else 1.0
        rows.append((c["name"], c["clean"] in CAD, defaults["mean_angle"], best, taubin, peer_best, factor, len(settings)))
        print(f"# {c['name']}: {len(settings)} settings, best {best['mean_angle']:.3f} {best['params']}", flush=True)
    print()
    print("| pair | CAD | w-HO defaults | w-HO best of the grid | its setting | settings run | Taubin default "
          "| peers' best | target (x peers' best) | best below Taubin default | best meets the target |")
    print("|---|---|---:|---:|---|---:|---:|---:|---:|---|---|")
    for name, cad, d, best, taubin, pb, factor, n in rows:
        s = ", ".join(f"{k}={v}" for k, v in sorted(best["params"].items()))
        print(f"| {name} | {'yes' if cad else 'no'} | {d:.2f} | {best['mean_angle']:.2f} | {s} | {n} | {taubin:.2f} "
              f"| {pb:.2f} | {factor * pb:.2f} ({factor}) | {'yes' if best['mean_angle'] < taubin else 'no'} "
              f"| {'yes' if best['mean_angle'] <= factor * pb else 'no'} |")
    below = sum(best["mean_angle"] < taubin for _, _, _, best, taubin, _, _, _ in rows)
    meets = sum(best["mean_angle"] <= f * pb for _, _, _, best, _, pb, f, _ in rows)
    print(f"\nBest of the grid below Taubin's default on {below} / {len(rows)} pairs; "
          f"meets the 0.6 x / 1.0 x target on {meets} / {len(rows)}.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
