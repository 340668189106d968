"""Cut Pursuit beyond the weighted-l0 slice (issue 3) through the numpy front door and the CLI:
every regularization / reduced combination, shrinkage and debiasing, the octree filter, the
paper's Table 3 trend, and clear errors for bad combinations."""
from __future__ import annotations

import hashlib
import itertools
import json
import subprocess
import sys

import numpy as np
import pytest

import meshfilters as mf
from meshfilters import _params
from meshfilters.sparsify import octree

FILTER = "generate_cut_pursuit_sparsification"
# The general variants run thousands of short PD iterations, each an OpenMP region: on a loaded
# machine libgomp's spinning threads make threads=2 up to 60x slower than threads=1 (reported to
# the lead). One thread here, except where the thread count itself is tested.
ONE = dict(threads=1)


def surface_cloud(n: int, seed: int) -> np.ndarray:
    """A wavy strip with a step (the C++ tests' cloud): parts of very different sizes."""
    rng = np.random.default_rng(seed)
    a = rng.uniform(-1, 1, n) * 3
    b = rng.uniform(-1, 1, n) * 2
    return np.ascontiguousarray(np.c_[a, b, 0.5 * np.sin(a) + 0.02 * rng.standard_normal(n)])


def spread(points: np.ndarray, sizes: np.ndarray | None = None):
    """(mean distance to the centroid, bounding-box diagonal), weighted by part sizes if given."""
    w = np.ones(len(points)) if sizes is None else sizes.astype(np.float64)
    c = (w[:, None] * points).sum(0) / w.sum()
    mean_dist = float((w * np.linalg.norm(points - c, axis=1)).sum() / w.sum())
    return mean_dist, float(np.linalg.norm(points.max(0) - points.min(0)))


def octree_reference(P: np.ndarray, levels: int):
    """Section 4.1 written directly: every cell split at its mean along every axis, `levels` times.
    Labels are numbered by the smallest point index of each cell."""
    cell = np.zeros(len(P), dtype=np.int64)
    for _ in range(levels):
        m = np.zeros((cell.max() + 1, P.shape[1]))
        np.add.at(m, cell, P)
        m /= np.bincount(cell)[:, None]
        bits = ((P > m[cell]) * (1 << np.arange(P.shape[1]))).sum(1)
        _, first, inverse = np.unique(cell * (1 << P.shape[1]) + bits, return_index=True, return_inverse=True)
        rank = np.empty(len(first), dtype=np.int64)
        rank[np.argsort(first)] = np.arange(len(first))
        cell = rank[inverse.ravel()]
    means = np.zeros((cell.max() + 1, P.shape[1]))
    np.add.at(means, cell, P)
    return cell, means / np.bincount(cell)[:, None]


# --- the weighted-l0 default is the l0 slice, unchanged ---------------------------------------

def test_l0_default_is_unchanged():
    # Recorded with the l0 slice (with its merge step) before the general variants existed.
    P = surface_cloud(3000, 7)
    r = mf.sparsify(P, alpha=1.0)
    assert len(r.points) == 245 and r.iterations == 11
    assert hashlib.sha256(r.labels.astype("<i4").tobytes()).hexdigest() == \
        "ef6e74b488eff9d89cc8e5bc12fe9dc0b542f7577047220cb287d0c8c25045dc"
    assert r.energy[-1] == pytest.approx(4143.803680854091, rel=1e-12)
    # Naming the defaults explicitly is the same path; beta, solver and debias do not touch it.
    s = mf.sparsify(P, alpha=1.0, regularization="l0", reduced="mean", beta=7.0, solver="pd", debias=True)
    np.testing.assert_array_equal(s.labels, r.labels)
    np.testing.assert_array_equal(s.points, r.points)
    t = mf.sparsify(P, alpha=1.0, target_points=300)
    assert len(t.points) == 297 and t.solves == 8
    assert hashlib.sha256(t.labels.astype("<i4").tobytes()).hexdigest() == \
        "db2c9f6814a1e1db11fe085c48d717718151414d4ed579c71d1d8cc3f6145814"


def test_defaults_come_from_the_declaration():
    f = _params.spec(FILTER)
    assert f.param("regularization").python_default == "l0"
    assert f.param("reduced").python_default == "mean"
    assert f.param("solver").python_default == "ppd"
    assert f.param("debias").python_default is False
    assert f.param("beta").min == 0
    assert _params.spec("generate_octree_sparsification").param("levels").python_default == 3


# --- every combination runs and descends ------------------------------------------------------

@pytest.mark.parametrize("regularization, reduced",
                         list(itertools.product(("l0", "l1", "tv", "l2"), ("mean", "l2", "l1", "tv"))))
def test_every_combination_descends(regularization, reduced):
    P = surface_cloud(400, 3)
    alpha = 1.0 if regularization == "l0" else 0.3
    r = mf.sparsify(P, alpha=alpha, regularization=regularization, reduced=reduced, beta=0.3, **ONE)
    assert len(r.energy) >= 2
    assert np.all(np.diff(r.energy) <= 0), r.energy
    assert r.energy[-1] < r.energy[0]
    assert r.labels.shape == (len(P),) and r.sizes.sum() == len(P)
    assert len(r.points) == len(r.sizes) == len(r.representatives) == r.labels.max() + 1
    assert np.all(np.isfinite(r.points))
    # Representatives are members of their part.
    assert np.all(r.labels[r.representatives] == np.arange(len(r.points)))
    if regularization != "l2":  # a differentiable R refines to single points (docs/cut_pursuit.md)
        assert 1 < len(r.points) < len(P)


@pytest.mark.parametrize("solver", ["ppd", "pd"])
def test_solvers_and_representatives(solver):
    P = surface_cloud(400, 4)
    r = mf.sparsify(P, alpha=1.0, reduced="l2", beta=2.0, solver=solver, representative="nearest_input",
                    **ONE)
    np.testing.assert_array_equal(r.points, P[r.representatives])


def test_thread_count_does_not_change_variants():
    P = surface_cloud(200, 5)  # small: threads=2 is the slow case on a loaded machine
    a = mf.sparsify(P, alpha=0.3, regularization="tv", reduced="tv", beta=0.3, threads=1)
    b = mf.sparsify(P, alpha=0.3, regularization="tv", reduced="tv", beta=0.3, threads=2)
    np.testing.assert_array_equal(a.labels, b.labels)
    np.testing.assert_array_equal(a.points, b.points)


# --- volume: l1 shrinks the bunny, debiasing restores it, l0 does not shrink ------------------

def test_l1_shrinks_the_bunny_and_debias_restores_it(bunny):
    P = np.ascontiguousarray(bunny[::2])  # every other point: same shape, half the time
    d_in, box_in = spread(P)
    last = (d_in, box_in)
    for beta in (1.0, 8.0):
        kw = dict(alpha=3.0, regularization="l0", reduced="l1", beta=beta, **ONE)
        r = mf.sparsify(P, **kw)
        d, box = spread(r.points, r.sizes)
        assert d < last[0] and box < last[1], (beta, d, box, last)
        last = (d, box)
        rd = mf.sparsify(P, debias=True, **kw)
        np.testing.assert_array_equal(rd.labels, r.labels)
        d_deb, _ = spread(rd.points, rd.sizes)
        assert d_deb == pytest.approx(d_in, rel=0.01)
        # The debiased points are the part means.
        means = np.zeros_like(rd.points)
        np.add.at(means, rd.labels, P)
        np.testing.assert_allclose(rd.points, means / rd.sizes[:, None], rtol=0, atol=1e-12 * box_in)
    assert last[0] < 0.99 * d_in  # a visible shrinkage at the larger beta


def test_l0_does_not_shrink_the_bunny(bunny):
    d_in, _ = spread(bunny)
    r = mf.sparsify(bunny, alpha=3.0)
    d, _ = spread(r.points, r.sizes)
    assert d == pytest.approx(d_in, rel=0.01)


# --- Table 3's trend ---------------------------------------------------------------------------

def test_output_size_falls_with_alpha_on_the_bunny(bunny):
    counts = [len(mf.sparsify(bunny, alpha=a).points) for a in (0.3, 1.0, 3.0, 10.0)]
    assert all(a > b for a, b in zip(counts, counts[1:])), counts


# --- the octree filter -------------------------------------------------------------------------

def test_octree_equals_the_reference_on_a_16x16_grid():
    P = np.array([(i, j) for i in range(16) for j in range(16)], dtype=np.float64)
    for levels in range(1, 6):
        r = octree(P, levels=levels)
        labels, means = octree_reference(P, levels)
        np.testing.assert_array_equal(r.labels, labels)
        np.testing.assert_allclose(r.points, means, rtol=0, atol=1e-9)
        assert len(r.points) == min(4 ** levels, 256)
        assert np.all(np.diff(r.energy) <= 0)


def test_octree_on_a_3d_cloud_and_the_bunny(bunny):
    for P in (surface_cloud(2000, 8), np.ascontiguousarray(bunny)):
        r = octree(P, levels=3)
        labels, means = octree_reference(P, 3)
        np.testing.assert_array_equal(r.labels, labels)
        np.testing.assert_allclose(r.points, means, rtol=0, atol=1e-9 * np.abs(P).max())


def test_octree_builds_no_graph_and_reports_its_energy_in_the_input_units():
    # alpha = 0: no edge enters the energy, so no graph is built (issue 18: the kNN graph was
    # 19.5 of 19.6 s); J = 1/2 sum |p - f|^2 with the unit 1 (no k parameter any more).
    P = surface_cloud(3000, 4) * 7.0 + 3.0
    r = octree(P, levels=3)
    assert r.seconds_graph == 0 and r.scale == 1
    assert r.energy[-1] == pytest.approx(0.5 * ((P - r.points[r.labels]) ** 2).sum(), rel=1e-12)
    assert r.energy[0] == pytest.approx(0.5 * ((P - P.mean(0)) ** 2).sum(), rel=1e-12)
    with pytest.raises(ValueError, match="unknown parameter 'k'"):
        octree(P, levels=3, k=10)


# --- bad parameters give clear errors ----------------------------------------------------------

@pytest.mark.parametrize("params, message", [
    (dict(beta=-1.0), "beta"),
    (dict(regularization="l1", target_points=201), "target_points"),
    (dict(graph="mesh_edges"), "mesh_edges needs the faces"),
    (dict(graph="delaunay"), "graph"),
    (dict(regularization="l3"), "regularization"),
    (dict(reduced="l0"), "reduced"),
    (dict(solver="newton"), "solver"),
    (dict(debias=2), "debias"),
])
def test_bad_combinations_give_value_errors(params, message):
    with pytest.raises(ValueError, match=message):
        mf.sparsify(surface_cloud(200, 9), **params)


@pytest.mark.parametrize("params, message", [
    (dict(levels=0), "levels"),
    (dict(levels=21), "levels"),
    (dict(alpha=1.0), "unknown parameter 'alpha'"),
])
def test_bad_octree_parameters_give_value_errors(params, message):
    with pytest.raises(ValueError, match=message):
        octree(surface_cloud(200, 9), **params)


# --- the CLI -----------------------------------------------------------------------------------

def cli(*args):
    """One real subprocess (the installed entry point path), the rest in-process (fast)."""
    return subprocess.run([sys.executable, "-P", "-m", "meshfilters.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=300)


def cli_in_process(capsys, *args):
    from meshfilters.cli import main

    code = main([str(a) for a in args])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_cli_octree_and_variant_flags(tmp_path, capsys):
    from meshfilters.mesh_files import load_mesh, save_mesh

    P = surface_cloud(1000, 10)
    save_mesh(tmp_path / "in.ply", P)
    r = cli("octree", tmp_path / "in.ply", tmp_path / "out.ply", "--levels", "2", "--json")
    assert r.returncode == 0, r.stderr
    out = load_mesh(tmp_path / "out.ply")
    assert json.loads(r.stdout)["components"] == len(out.V) == len(octree(P, levels=2).points)
    code, stdout, stderr = cli_in_process(capsys, "sparsify", tmp_path / "in.ply", tmp_path / "out2.ply",
                                          "--regularization", "tv", "--reduced", "tv", "--alpha", "0.3",
                                          "--beta", "0.3", "--debias", "true", "--json", "--no-progress",
                                          "--threads", "1")
    assert code == 0, stderr
    assert json.loads(stdout)["components"] == len(
        mf.sparsify(P, regularization="tv", reduced="tv", alpha=0.3, beta=0.3, debias=True, **ONE).points)
    code, _, stderr = cli_in_process(capsys, "octree", tmp_path / "in.ply", tmp_path / "out3.ply", "--levels", "0")
    assert code == 2 and "levels" in stderr
    code, _, stderr = cli_in_process(capsys, "sparsify", tmp_path / "in.ply", tmp_path / "out4.ply",
                                     "--regularization", "l1", "--target-points", "1001")
    assert code == 2 and "target_points" in stderr
    code, _, stderr = cli_in_process(capsys, "sparsify", tmp_path / "in.ply", tmp_path / "out4.ply",
                                     "--graph", "mesh_edges")
    assert code == 2 and "mesh_edges needs the faces" in stderr and not (tmp_path / "out4.ply").exists()


def test_cli_help_shows_the_new_flags(capsys):
    from meshfilters.cli import main

    for cmd, names in (("sparsify", ("regularization", "reduced", "beta", "solver", "debias")),
                       ("octree", ("levels",))):
        with pytest.raises(SystemExit):
            main([cmd, "--help"])
        text = capsys.readouterr().out
        for n in names:
            assert f"--{n}" in text
