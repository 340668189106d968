"""w-HO's vertex fidelity eta (folding-free update (30)) at 0.1 / 0.2 / 0.3 / 0.5, every other
parameter automatic, on every case of bench_denoise_auto.py and on generated tori (smooth, curved
everywhere, a coarse and a fine one): does a mesh-dependent eta help? Prints a markdown table of
the mean angle error against the clean normals, with the 25th percentile of the bend |N_f - N_g|
of the filtered normals across edges (the statistic a rule would have read: flat regions give
~0.0003, scans 0.010-0.017). docs/denoising_auto.md says what came of it.

    python3 scripts/bench/eta_by_mesh.py [--cases SUBSTR,...] [--threads 2] [--no-tori]
"""
from __future__ import annotations

import argparse

import numpy as np

import meshfilters as mf
from auto_common import edge_face_pairs, mean_angle, synthetic
from bench_denoise_auto import cases, load_case
from meshfilters import samples

ETAS = (0.1, 0.2, 0.3, 0.5)


def bend_quartile(N, F):
    a, b = edge_face_pairs(F, int(F.max()) + 1)
    return float(np.percentile(np.linalg.norm(N[a] - N[b], axis=1), 25))


def row(name, Vn, V, F, threads):
    errs = []
    for eta in ETAS:
        r = mf.denoise(Vn, F, "high_order", threads=threads, eta=eta)
        if eta == 0.1:
            bend = bend_quartile(r.normals, F)  # the filtered normals do not depend on eta
        errs.append(mean_angle(r.V, V, F))
    best = ETAS[int(np.argmin(errs))]
    print(f"| {name} | {bend:.4f} | " + " | ".join(f"{x:.2f}" for x in errs) + f" | {best} |", flush=True)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cases", default="")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--no-tori", action="store_true")
    a = ap.parse_args()
    print("| case | bend q25 | " + " | ".join(f"eta {e}" for e in ETAS) + " | best |")
    print("|---|---:|" + "---:|" * len(ETAS) + "---|")
    for c in cases([s for s in a.cases.split(",") if s]):
        Vn, V, F = load_case(c)
        row(c["name"], Vn, V, F, a.threads)
    if not a.no_tori:
        for nu, nv in ((96, 48), (320, 160)):
            V, F = samples.torus(nu=nu, nv=nv)
            F = F.astype(np.int32)
            for level in (0.1, 0.3):
                row(f"torus {nu}x{nv} random {level}", synthetic(V, F, "random", level, 3), V, F, a.threads)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
