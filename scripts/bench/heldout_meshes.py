"""w-HO at its automatic defaults on meshes of ../shared/data that no part of the rule or of the
benchmark used (cad, casting, rocker-arm, blade, angel, armadillo-26k, rabbit), with Gaussian noise
along the vertex normals (0.3, 0.5 h: a noise kind the benchmark does not have) and in random
directions (0.2, 0.5 h), seed 4: the held-out check of a rule revision. Prints a markdown table
(mean angle error against the clean normals, foldovers against them, faces of the output against
their neighbours) and writes the numbers to --json; with --compare OLD.json (the same script run
on an earlier build) it prints old -> new.

    python3 scripts/bench/heldout_meshes.py --json /tmp/new.json [--compare /tmp/old.json]
"""
from __future__ import annotations

import argparse
import json

import meshfilters as mf
from auto_common import mesh, synthetic
from bench_denoise_auto import metrics

MESHES = ["cad", "casting", "rocker-arm", "blade", "angel", "armadillo-26k", "rabbit"]
NOISE = [("normal", 0.3), ("normal", 0.5), ("random", 0.2), ("random", 0.5)]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", default="")
    ap.add_argument("--compare", default="")
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    old = json.load(open(a.compare)) if a.compare else {}
    res = {}
    print("| case | L | mean angle | foldovers | self-folds |")
    print("|---|---:|---:|---:|---:|")
    for name in MESHES:
        V, F = mesh(name)
        for kind, level in NOISE:
            r = mf.denoise(synthetic(V, F, kind, level, 4), F, "high_order", threads=a.threads)
            key = f"{name} {kind} {level}"
            m = metrics(r.V, V, F)  # the benchmark's own measures
            res[key] = dict(L=r.noise_estimate, angle=m["mean_angle"], folds=m["foldovers"], self=m["self_folds"])
            cells = [f"{res[key]['angle']:.2f}", str(res[key]["folds"]), str(res[key]["self"])]
            if key in old:
                o = old[key]
                cells = [f"{o['angle']:.2f} -> {cells[0]}", f"{o['folds']} -> {cells[1]}", f"{o['self']} -> {cells[2]}"]
            print(f"| {key} | {r.noise_estimate:.3f} | " + " | ".join(cells) + " |", flush=True)
    if a.json:
        json.dump(res, open(a.json, "w"), indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
