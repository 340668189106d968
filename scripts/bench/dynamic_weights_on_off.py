"""w-HO with its dynamic weights forced on and off, every other parameter automatic, on every case
of bench_denoise_auto.py: is the rule's bound on the noise level (docs/denoising_auto.md) on the
right side of each case? Prints a markdown table: the level L, the share of the noisy input's faces
that point against their neighbours, mean angle error against the clean normals and foldovers
where the clean mesh is not folded itself, for on and off.

    python3 scripts/bench/dynamic_weights_on_off.py [--cases SUBSTR,...] [--threads 2]
"""
from __future__ import annotations

import argparse
import sys

import meshfilters as mf
from auto_common import opposed_faces
from bench_denoise_auto import cases, load_case, metrics


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cases", default="")
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    print("| case | L | input faces folded % | on: mean angle / folds | off: mean angle / folds | better | rule |")
    print("|---|---:|---:|---:|---:|---|---|")
    agree = total = 0
    for c in cases([s for s in a.cases.split(",") if s]):
        Vn, V, F = load_case(c)
        res = {}
        for dyn in (True, False):
            r = mf.denoise(Vn, F, "high_order", threads=a.threads, dynamic_weights=dyn)
            res[dyn] = metrics(r.V, V, F)
        # What the rule picks, read from the automatic values of a one-iteration run.
        probe = mf.denoise(Vn, F, "normals_only", threads=a.threads, max_iterations=1)
        rule = "on" if "dynamic_weights=1" in probe.auto_parameters else "off"
        better = "on" if res[True]["mean_angle"] < res[False]["mean_angle"] else "off"
        agree += better == rule
        total += 1
        print(f"| {c['name']} | {r.noise_estimate:.3f} | {100 * opposed_faces(Vn, F).mean():.2f} | "
              f"{res[True]['mean_angle']:.2f} / {res[True]['foldovers_elsewhere']} | "
              f"{res[False]['mean_angle']:.2f} / {res[False]['foldovers_elsewhere']} | {better} | {rule} |", flush=True)
    print(f"\nThe rule picks the better setting on {agree} of {total} cases.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
