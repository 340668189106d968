"""Shared pieces of the automatic-parameter scripts: data, noise, metrics (numpy only)."""
from __future__ import annotations

import numpy as np

import common

PAIRS = [("block-noisy", "block"), ("fandisk-noisy-0.3", "fandisk"), ("fandisk-noisy-0.7", "fandisk"),
         ("twelve-noisy-impulsive", "twelve"), ("sharp-sphere-noisy", "sharp-sphere"),
         ("trim-star-noisy", "trim-star"), ("igea-8k-noisy", "igea-8k"), ("nicolo-noisy", "nicolo"),
         ("nicolo-noisy-impulsive", "nicolo"), ("pierrot-noisy-impulsive", "pierrot"),
         ("julius-noisy", "julius"), ("bunny-gmnf-noisy", "bunny-gmnf"), ("kinect-cone", "kinect-cone-gt"),
         ("kinect-pyramid", "kinect-pyramid-gt")]
CAD = {"block", "fandisk", "twelve", "sharp-sphere", "trim-star", "kinect-cone-gt", "kinect-pyramid-gt",
       "part-lp", "joint"}
# The rule was tuned on these (docs/denoising_auto.md); everything else is held out.
TUNING_PAIRS = {"block-noisy", "igea-8k-noisy", "twelve-noisy-impulsive"}
TUNING_SYNTHETIC = {"fandisk"}


def mesh(name):
    V, F = common.load(name)
    return np.ascontiguousarray(V, dtype=np.float64), np.ascontiguousarray(F, dtype=np.int32)


def vertex_normals(V, F):
    c = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    n = np.zeros_like(V)
    for k in range(3):
        np.add.at(n, F[:, k], c)
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)


def mean_edge(V, F):
    e = np.unique(np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0)
    return float(np.linalg.norm(V[e[:, 0]] - V[e[:, 1]], axis=1).mean())


def synthetic(V, F, kind, level, seed):
    """kind 'random': Gaussian in random directions (std of the length = level x h, the paper's);
    'normal': along the vertex normals; 'impulsive': along the normals, 10 % of the vertices."""
    rng = np.random.default_rng(seed)
    h = mean_edge(V, F)
    if kind == "random":
        d = rng.normal(size=V.shape)
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        return V + d * rng.normal(0, level * h, (len(V), 1))
    n = vertex_normals(V, F)
    g = rng.normal(0, level * h, (len(V), 1))
    if kind == "impulsive":
        g *= rng.uniform(size=(len(V), 1)) < 0.1
    return V + n * g


def face_normals(V, F):
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)


def edge_face_pairs(F, nv):
    """(a, b): the pairs of faces that share an edge (consecutive faces around an edge of a
    non-manifold fan count as pairs); nv bounds the vertex ids."""
    e = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1).astype(np.int64)
    key = e[:, 0] * nv + e[:, 1]
    face = np.tile(np.arange(len(F)), 3)[np.argsort(key, kind="stable")]
    key = np.sort(key, kind="stable")
    same = key[1:] == key[:-1]
    return face[:-1][same], face[1:][same]


def opposed_faces(V, F):
    """Faces whose normal points against the area-weighted sum of their edge neighbours' normals:
    folds of the surface itself, whatever the reference (some clean meshes of ../shared/data
    have them, and a fold-free result then disagrees with the clean normals there)."""
    c = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    a, b = edge_face_pairs(F, len(V))
    around = np.zeros_like(c)
    np.add.at(around, a, c[b])
    np.add.at(around, b, c[a])
    return (c * around).sum(1) < 0


def angle_errors(V, Vc, F):
    """Per-face angle (degrees) between the normals of V and of the clean Vc."""
    a, b = face_normals(V, F), face_normals(Vc, F)
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), (a * b).sum(1)))


def mean_angle(V, Vc, F):
    return float(angle_errors(V, Vc, F).mean())
