#!/usr/bin/env python3
"""A candidate noise estimator measured beside the chosen one (docs/noise_estimation.md,
"Differences of umbrella residuals"): numpy only, not used by the filters.

    python3 scripts/bench/noise_residual_differences.py

For each mesh, clean and with Gaussian noise along the vertex normals of 0.05-0.3 h (seed 1),
prints two raw MAD scales over the mean edge length h (before the estimator's two corrections
for strong noise):
- "umbrella": 1.4826 median |r_i|, r_i = n_i . (v_i - mean of the ring) / sqrt(1 + 1/k_i), the
  chosen estimator's residual;
- "difference": 1.4826 median |r_i - r_j| / sqrt(var_ij) over interior edges (i, j), var_ij the
  variance of r_i - r_j per unit of white normal noise, exact for the triangulation:
  2 - 2 (c_ij / (k_i k_j) - 1 / k_i - 1 / k_j) / (s_i s_j), c_ij the two vertices' common
  neighbours, s = sqrt(1 + 1/k). A smooth (curvature) part of the residual cancels in the
  difference; white noise does not.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

import auto_common as ac

MESHES = ["block", "fandisk", "part-lp", "joint", "twelve", "sharp-sphere", "trim-star",
          "bunny-gmnf", "igea-8k", "nicolo", "pierrot", "julius"]
LEVELS = [0.0, 0.05, 0.1, 0.2, 0.3]


def scales(V, F):
    nv = len(V)
    E = np.unique(np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0)
    A = sp.coo_matrix((np.ones(2 * len(E)), (np.r_[E[:, 0], E[:, 1]], np.r_[E[:, 1], E[:, 0]])),
                      shape=(nv, nv)).tocsr()
    k = np.maximum(np.asarray(A.sum(1)).ravel(), 1)
    n = ac.vertex_normals(V, F)
    s = np.sqrt(1 + 1 / k)
    r = np.einsum("ij,ij->i", n, V - (A @ V) / k[:, None]) / s
    a, b = F.ravel(), F[:, [1, 2, 0]].ravel()
    key, count = np.unique(np.minimum(a, b) * nv + np.maximum(a, b), return_counts=True)
    on_boundary = np.zeros(nv, bool)
    on_boundary[key[count != 2] // nv] = on_boundary[key[count != 2] % nv] = True
    ok = ~on_boundary & (k >= 3)
    e = E[ok[E[:, 0]] & ok[E[:, 1]]]
    i, j = e[:, 0], e[:, 1]
    common = np.asarray(A[i].multiply(A[j]).sum(1)).ravel()
    cross = (common / (k[i] * k[j]) - 1 / k[i] - 1 / k[j]) / (s[i] * s[j])
    d = (r[i] - r[j]) / np.sqrt(2 - 2 * cross)
    h = float(np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1).mean())
    return 1.4826 * np.median(np.abs(r[ok])) / h, 1.4826 * np.median(np.abs(d)) / h


def main():
    print("| mesh | " + " | ".join(f"{lv:g} h: umbrella / difference" for lv in LEVELS) + " |")
    print("|---|" + "---:|" * len(LEVELS))
    for name in MESHES:
        V, F = ac.mesh(name)
        cells = []
        for lv in LEVELS:
            u, d = scales(ac.synthetic(V, F, "normal", lv, 1) if lv > 0 else V, F)
            cells.append(f"{u:.3f} / {d:.3f}")
        print(f"| {name} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
