"""Tiled Cut Pursuit on dask.distributed (meshfilters/tiled.py), on small generated scenes: one tile
is exactly one process, tilings agree with one process, a 2-worker LocalCluster, a killed worker,
several input files, the global target count, attributes carried over, bad input."""
from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from support.helpers import REPO, need

try:
    import distributed  # noqa: F401
    import laspy
    import lazrs  # noqa: F401
    import scipy  # noqa: F401
except ImportError:
    need("dask.distributed, laspy, lazrs and scipy (pip install 'meshfilters[dask]')")

sys.path.insert(0, str(REPO / "samples"))
import lidar_scene  # noqa: E402

import meshfilters as mf  # noqa: E402
from meshfilters import lidar, tiled  # noqa: E402

N = 30000
ALPHA = 1.0


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    p = tmp_path_factory.mktemp("tiled") / "scene.laz"
    lidar_scene.write_scene(p, N, seed=2, point_format=7)
    return p


@pytest.fixture(scope="module")
def one(scene):
    xyz = lidar.read_xyz(scene, 0, N)
    return xyz, mf.sparsify(xyz, alpha=ALPHA, representative="nearest_input")


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c, \
            Client(c) as cl:
        yield cl


def _run(client, scene, tmp_path, **kw):
    kw.setdefault("alpha", ALPHA)
    return tiled.sparsify_tiled(scene, tmp_path / "out.laz", client=client, progress=False,
                                representative="nearest_input", **kw)


def test_one_tile_is_one_process(client, scene, one, tmp_path):
    """With a single tile the task solves the whole cloud on its own kNN graph through the core:
    the same parts, count and J0 as meshfilters.sparsify."""
    xyz, r = one
    t = _run(client, scene, tmp_path, tiles=1)
    assert t.count == len(r.points)
    assert np.array_equal(t.representatives, np.sort(np.asarray(r.representatives, dtype=np.int64)))
    assert t.energy == pytest.approx(r.energy[-1], rel=1e-9)
    assert t.scale == pytest.approx(r.scale, rel=1e-12)
    assert t.freed == (0.0, 0.0)


@pytest.mark.parametrize("tiles", ["2x2", "3x3"])
def test_tiling_invariance(client, scene, one, tmp_path, tiles):
    """J0 within 0.5 % and the count within 3 % of one process (1 % at 1M points:
    docs/benchmarks_tiled.md); every point in exactly one part; density at the borders as elsewhere."""
    xyz, r = one
    t = _run(client, scene, tmp_path, tiles=tiles)
    assert t.sizes.sum() == N
    assert abs(t.energy / r.energy[-1] - 1) < 0.005, (t.energy, r.energy[-1])
    assert abs(t.count / len(r.points) - 1) < 0.03, (t.count, len(r.points))
    assert t.freed[0] > 0  # the borders were re-solved
    grid = tiled.plan_grid([lidar.check_lidar(scene)], tiled.parse_tiles(tiles))
    lines = [(0, grid.x0 + i * grid.sx) for i in range(1, grid.nx)] + [(1, grid.y0 + j * grid.sy) for j in range(1, grid.ny)]

    def near(p):
        return np.any([np.abs(p[:, c] - v) < 3 * t.scale for c, v in lines], axis=0)

    def rate(out):  # output points per input point near the borders / elsewhere
        a, b = near(xyz), near(out)
        return (b.sum() / a.sum()) / ((~b).sum() / (~a).sum())
    # against one process on the same lines (the scene's content differs near them)
    ratio = rate(xyz[t.representatives]) / rate(xyz[np.asarray(r.representatives)])
    assert 0.85 < ratio < 1.15, ratio


def test_empty_tiles(client, scene, tmp_path):
    """A cloud that leaves tiles of its bounding box empty (an L-shaped survey; the dragon at 64
    tiles): those tiles contribute nothing, the others give the one-process result to 0.5 %."""
    info = lidar.check_lidar(scene)
    xyz = lidar.read_xyz(scene, 0, N)
    mid = (xyz.min(0) + xyz.max(0)) / 2
    keep = np.flatnonzero((xyz[:, 0] < mid[0]) | (xyz[:, 1] < mid[1]))
    ell = tmp_path / "ell.laz"
    lidar.copy_records([scene], keep, ell, info.header)
    grid = tiled.plan_grid([lidar.check_lidar(ell)], tiled.parse_tiles("2x2"))
    q = xyz[keep]
    ix = np.clip(((q[:, 0] - grid.x0) // grid.sx).astype(int), 0, grid.nx - 1)
    iy = np.clip(((q[:, 1] - grid.y0) // grid.sy).astype(int), 0, grid.ny - 1)
    assert np.bincount(iy * grid.nx + ix, minlength=grid.count).min() == 0  # a tile is empty
    r = mf.sparsify(q, alpha=ALPHA, representative="nearest_input")
    t = _run(client, ell, tmp_path, tiles="2x2")
    assert t.sizes.sum() == len(keep)
    assert abs(t.energy / r.energy[-1] - 1) < 0.005, (t.energy, r.energy[-1])
    assert abs(t.count / len(r.points) - 1) < 0.03, (t.count, len(r.points))


def test_a_reused_scratch_folder_holds_nothing_of_an_earlier_call(client, scene, tmp_path):
    """The buckets and cached tile graphs of a call with more points must not leak into the next
    call given the same scratch folder."""
    info = lidar.check_lidar(scene)
    half = tmp_path / "half.laz"
    lidar.copy_records([scene], np.arange(N // 2), half, info.header)
    fresh = _run(client, half, tmp_path, tiles="2x2", chunk=5000)
    scratch = tmp_path / "scratch"
    _run(client, scene, tmp_path, tiles="2x2", scratch=scratch, chunk=5000)  # 6 chunks, then 3
    again = _run(client, half, tmp_path, tiles="2x2", scratch=scratch, chunk=5000)
    assert again.sizes.sum() == N // 2
    assert np.array_equal(again.representatives, fresh.representatives)
    assert again.energy == fresh.energy


def test_attributes_of_representatives_round_trip(client, scene, tmp_path):
    t = _run(client, scene, tmp_path, tiles="2x2")
    a, b = laspy.read(scene), laspy.read(tmp_path / "out.laz")
    assert len(b.points) == t.count
    assert np.array_equal(b.points.array, a.points.array[t.representatives])  # every dimension, extra bytes
    assert b.header.point_format.id == 7
    assert np.array_equal(b.header.scales, a.header.scales) and np.array_equal(b.header.offsets, a.header.offsets)
    assert lidar.crs_wkt(b.header) == lidar.crs_wkt(a.header) == lidar_scene.CRS_WKT


def test_means_replace_the_coordinates_only(client, scene, tmp_path):
    t = tiled.sparsify_tiled(scene, tmp_path / "m.laz", client=client, tiles="2x2", alpha=ALPHA, progress=False)
    a, b = laspy.read(scene), laspy.read(tmp_path / "m.laz")
    assert np.allclose(np.c_[b.x, b.y, b.z], t.points, atol=0.0006)
    assert np.array_equal(np.asarray(b.intensity), np.asarray(a.intensity)[t.representatives])


def test_several_files_are_one_cloud(client, scene, tmp_path):
    info = lidar.check_lidar(scene)
    half = N // 2
    f1, f2 = tmp_path / "a.laz", tmp_path / "b.laz"
    lidar.copy_records([scene], np.arange(half), f1, info.header)
    lidar.copy_records([scene], np.arange(half, N), f2, info.header)
    whole = _run(client, scene, tmp_path, tiles="2x2")
    parts = tiled.sparsify_tiled([f1, f2], tmp_path / "ab.laz", client=client, tiles="2x2", alpha=ALPHA,
                                 progress=False, representative="nearest_input")
    assert np.array_equal(parts.representatives, whole.representatives)
    assert parts.energy == pytest.approx(whole.energy, rel=1e-12)


def test_global_target_count(client, scene, tmp_path):
    t = _run(client, scene, tmp_path, tiles="2x2", alpha=None, target_points=2000)
    assert abs(t.count - 2000) <= 20, (t.count, t.searched, t.message)
    assert t.message == ""


def test_a_killed_worker_costs_a_retry_not_the_result(scene, tmp_path, monkeypatch):
    """Tile 0's first attempt kills its worker process (SIGKILL); the nanny restarts it, the
    scheduler runs the task again and the result is that of an undisturbed run."""
    from distributed import Client, LocalCluster
    marker = tmp_path / "killed"
    monkeypatch.setenv(tiled.KILL_ONCE_ENV, str(marker))  # the workers inherit it
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c, \
            Client(c) as cl:
        t = _run(cl, scene, tmp_path, tiles="2x2")
    assert marker.exists()
    monkeypatch.delenv(tiled.KILL_ONCE_ENV)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c, \
            Client(c) as cl:
        ref = _run(cl, scene, tmp_path, tiles="2x2")
    assert np.array_equal(t.representatives, ref.representatives)
    assert t.energy == ref.energy


def test_bad_input_is_refused_before_work(client, scene, tmp_path):
    with pytest.raises(ValueError, match="either alpha or target_points"):
        tiled.sparsify_tiled(scene, None, client=client, tiles=4)
    with pytest.raises(ValueError, match="square number"):
        tiled.parse_tiles("5")
    with pytest.raises(ValueError, match="target_points must be"):
        tiled.sparsify_tiled(scene, None, client=client, target_points=N + 1)
    other = tmp_path / "other.las"
    lidar_scene.write_scene(other, 1000, seed=1, point_format=1)
    with pytest.raises(lidar.LidarError, match="differ in point format"):
        tiled.sparsify_tiled([scene, other], None, client=client, alpha=1.0)
    with pytest.raises(ValueError, match="halo"):
        tiled.sparsify_tiled(scene, None, client=client, tiles="3x3", alpha=1.0, halo=0.01, progress=False)


def test_cli_tiles_on_a_local_cluster(scene, tmp_path):
    out = tmp_path / "cli.laz"
    env = dict(os.environ)
    p = subprocess.run([sys.executable, "-P", "-m", "meshfilters.cli", "sparsify", str(scene), str(out), "--tiles", "4",
                        "--workers", "2", "--alpha", str(ALPHA), "--json"], capture_output=True, text=True,
                       timeout=600, env=env)
    assert p.returncode == 0, p.stderr
    import json
    s = json.loads(p.stdout.strip().splitlines()[-1])
    assert s["tiles"] == 4 and s["components"] == len(laspy.read(out).points)
    bad = subprocess.run([sys.executable, "-P", "-m", "meshfilters.cli", "sparsify", str(scene), str(out), "--tiles", "4",
                          "--regularization", "l1"], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "--regularization" in bad.stderr


def test_a_graph_cached_for_another_halo_is_not_read(scene, tmp_path):
    """A task of a failed (too narrow) attempt can still be running when the retry removes the
    bucket folder and write its tile graph afterwards: the retry, with a wider halo, must build
    its own graph, not read that one."""
    from dataclasses import replace

    info = lidar.check_lidar(scene)
    grid = tiled.plan_grid([info], tiled.parse_tiles("2x2"))
    wide = replace(grid, halo=1.5 * grid.halo)
    tiled.bucket_task(str(scene), 0, 0, N, wide, str(tmp_path), 0)
    xyz, gidx, core, e = tiled._tile_graph(str(tmp_path), 0, wide, 10)
    # What a straggler of the narrow attempt would leave behind: a graph under the narrow halo.
    stale = tmp_path / "bucket" / "graph"
    np.savez(stale / f"0_10_{float(grid.halo)!r}.npz", e=np.zeros((1, 2), np.int32))
    np.savez(stale / "0_10.npz", e=np.zeros((1, 2), np.int32))  # the name before the halo was in it
    again = tiled._tile_graph(str(tmp_path), 0, wide, 10)[3]
    np.testing.assert_array_equal(again, e)
    assert len(e) > len(xyz)  # a real kNN graph, not the stale single edge
