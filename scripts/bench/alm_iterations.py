"""What w-HO's ALM iteration count buys: mean angle error (degrees, against the clean normals)
at its automatic defaults with max_iterations capped at K, on the 14 noisy/clean pairs and on
synthetic Gaussian noise in random directions (seed 1). Measures whether fewer iterations
(the only lever left for the dragon's 15 s, docs/benchmarks_scaling.md) would change results,
and how the ALM's change |N^k - N^(k-1)| behaves where eps = 1e-4 is never reached.

    python3 scripts/bench/alm_iterations.py [--caps 20,30,50,100,300] [--cases SUBSTR,...]
                                            [--levels 0.03,0.05,0.1,0.3] [--cache FILE]
"""
from __future__ import annotations

import argparse
import json
import os

import meshfilters as mf
from bench_denoise_auto import SYNTH_MESHES, cases, load_case, metrics


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--caps", default="20,30,50,100,300")
    ap.add_argument("--cases", default="")
    ap.add_argument("--levels", default="0.03,0.05,0.1,0.3")
    ap.add_argument("--cache", default="/tmp/alm_iterations.json")
    a = ap.parse_args()
    caps = [int(x) for x in a.caps.split(",")]
    work = [(c["name"], c) for c in cases() if "noisy" in c]
    for m in SYNTH_MESHES:
        for lvl in (float(x) for x in a.levels.split(",")):
            work.append((f"{m} random {lvl}", {"clean": m, "kind": "random", "level": lvl}))
    select = [s for s in a.cases.split(",") if s]
    work = [(n, c) for n, c in work if not select or any(s in n for s in select)]
    cache = json.load(open(a.cache)) if os.path.exists(a.cache) else {}
    print("| case | L | " + " | ".join(f"K = {k}" for k in caps) +
          " | iterations at K = 100 | change at 30 / 100 | K = 30 against 100 |")
    print("|---|---:|" + "---:|" * len(caps) + "---:|---:|---:|")
    for name, c in work:
        Vn, V, F = load_case(c)  # a pair, or synthetic noise (seed 1) on the clean mesh
        r = cache.setdefault(name, {})
        for k in caps:
            if str(k) not in r:
                d = mf.denoise(Vn, F, "high_order", max_iterations=k)
                r[str(k)] = {"angle": metrics(d.V, V, F)["mean_angle"], "its": d.iterations, "L": d.noise_estimate,
                             "change": list(d.change), "seconds_filter": d.seconds_filter}
        with open(a.cache, "w") as f:
            json.dump(cache, f)
        full = r.get("100", r[str(caps[-1])])
        ch = full["change"]
        at30 = ch[29] if len(ch) >= 30 else float("nan")
        ratio = r["30"]["angle"] / full["angle"] if "30" in r else float("nan")
        print(f"| {name} | {full['L']:.3f} | " + " | ".join(f"{r[str(k)]['angle']:.3f}" for k in caps) +
              f" | {full['its']} | {at30:.1e} / {ch[-1]:.1e} | {ratio:.3f} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
