"""Tiled weighted-l0 Cut Pursuit on dask.distributed, for LAS/LAZ clouds larger than one process.

One module of about 700 lines: the passes' task functions are pickled by dask by their module
path and share the tile geometry helpers; splitting them would not make a piece usable alone.

Method (docs/tiled.md): the cloud is cut into an nx by ny grid of tiles in x, y; each worker reads
its own tile plus a halo from files it wrote itself while bucketing the input (the client only
reads headers). Every task builds the kNN graph of its points and calls the package's own core
(``meshfilters.sparsify`` with that graph, ``graph="mesh_edges"``), so a tile solves exactly the
one-process problem restricted to its points, at one global alpha (absolute weight alpha * L^4,
L the global mean kNN edge length):

  pass 0  (alpha given) the global L, summed over tiles;  (target_points) a global alpha search:
          every tile solves a few alphas, the counts are summed, log-log interpolation;
  pass 1  each tile keeps the parts that lie in its core and have no graph edge leaving it;
          the other points of its core are freed;
  pass 2  a grid shifted by half a tile solves the freed points (graph restricted to them: edges
          to kept parts are cut whatever the freed points do, so this is the same J0 up to a
          constant) and keeps what lies inside its cores the same way;
  pass 3  what is left (small blobs where pass-2 borders cross pass-1 borders) in one task.

Every part of the result was decided by a solve that saw both sides of every tile border near
it, so there is no seam; the energy is J0 of the one-process problem on the same graph.
"""
from __future__ import annotations

import os
import resource
import shutil
import signal
import tempfile
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from . import lidar

KILL_ONCE_ENV = "MESHFILTERS_TILED_KILL_ONCE"  # test hook: a marker path; pass-1 of tile 0 dies once
BYTES_PER_POINT = 1200  # peak worker memory per region point, measured (docs/benchmarks_tiled.md)
WORKER_BASE = 200 * 2**20  # a worker's own memory (Python, numpy, dask, the core) before a tile


class HaloError(ValueError):
    """The halo is narrower than the kNN graph needs at some tile border; ``needed`` is enough."""

    def __init__(self, message: str, needed: float):
        super().__init__(message, needed)
        self.needed = needed

    def __str__(self) -> str:
        return self.args[0]


@dataclass(frozen=True)
class Grid:
    """An nx by ny grid over x, y with cell size (sx, sy) starting at (x0, y0); halo h (units)."""

    x0: float
    y0: float
    sx: float
    sy: float
    nx: int
    ny: int
    halo: float
    bounds: tuple = ((-np.inf, -np.inf), (np.inf, np.inf))  # the cloud's x, y bounds

    def cell(self, t: int):
        i, j = t % self.nx, t // self.nx
        return (self.x0 + i * self.sx, self.y0 + j * self.sy, self.x0 + (i + 1) * self.sx, self.y0 + (j + 1) * self.sy)

    def core_of(self, xyz) -> np.ndarray:
        i = np.clip(np.floor((xyz[:, 0] - self.x0) / self.sx), 0, self.nx - 1).astype(np.int64)
        j = np.clip(np.floor((xyz[:, 1] - self.y0) / self.sy), 0, self.ny - 1).astype(np.int64)
        return i + self.nx * j

    def in_region(self, xyz, t: int) -> np.ndarray:
        x0, y0, x1, y1 = self.cell(t)
        h = self.halo
        return (xyz[:, 0] >= x0 - h) & (xyz[:, 0] < x1 + h) & (xyz[:, 1] >= y0 - h) & (xyz[:, 1] < y1 + h)

    @property
    def count(self) -> int:
        return self.nx * self.ny


@dataclass
class TiledResult:
    """Result of :func:`sparsify_tiled`.

    count            output points
    representatives  (count,) int64 sorted: global indices of the kept input points (file order,
                     files in the order given)
    points           (count, 3) float64: part means (representative="mean") or the
                     representatives' coordinates
    sizes            (count,) input points per part
    alpha            the dimensionless alpha (as in ``meshfilters.sparsify``); alpha_abs = alpha L^4
    scale            L, the global mean kNN edge length
    energy           J0 of the result in normalised units (as ``SparsifyResult.energy[-1]``)
    rms              RMS distance of the input points to their part's mean (cloud units)
    freed            fraction of the points re-solved in pass 2 and pass 3
    tiles, seconds, peak_rss   tile count, wall time, peak RSS (bytes) of the worker processes
    largest_tile     points of the largest tile with its halo (what one task holds)
    """

    count: int
    representatives: np.ndarray
    points: np.ndarray
    sizes: np.ndarray
    alpha: float
    alpha_abs: float
    scale: float
    energy: float
    rms: float
    freed: tuple
    tiles: int
    seconds: float
    peak_rss: int
    largest_tile: int = 0
    searched: list = field(default_factory=list)
    message: str = ""


# ---------------------------------------------------------------- helpers run inside the tasks

def _rss() -> int:
    """Peak resident memory of this process (VmHWM; ru_maxrss where /proc is missing)."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def _save(path: Path, **arrays) -> None:
    """Atomic: a retried task overwrites, a killed one leaves no half file."""
    tmp = path.with_name(path.name + f".{os.getpid()}.tmp.npz")
    np.savez(tmp, **arrays)
    os.replace(tmp, path)


def _knn_edges(xyz: np.ndarray, k: int):
    """Symmetrised kNN graph (as the core's): unique (u < v) local edges and k-th distances."""
    from scipy.spatial import cKDTree
    n = len(xyz)
    kk = min(k, n - 1)
    if kk < 1:
        return np.zeros((0, 2), np.int64), np.zeros(n)
    d, i = cKDTree(xyz).query(xyz, kk + 1)
    src = np.repeat(np.arange(n), kk + 1)
    dst = i.ravel()
    keep = src != dst
    src, dst = src[keep], dst[keep]
    # a point with more than k copies may miss itself: keep k neighbours per point, as the core
    u, v = np.minimum(src, dst), np.maximum(src, dst)
    key = np.unique(u * n + v)
    return np.column_stack([key // n, key % n]), d[:, -1]


def _lengths(xyz, e):
    return np.linalg.norm(xyz[e[:, 0]] - xyz[e[:, 1]], axis=1)


def _weights(length, L):
    return 1.0 / np.maximum(length * length, (0.01 * L) ** 2)


def _solve(xyz, e, alpha_abs, merge, threads):
    """The core on this point set and graph at absolute l0 weight alpha_abs: part labels."""
    import meshfilters as mf
    n = len(xyz)
    if n == 0:
        return np.zeros(0, np.int32)
    if len(e) == 0:
        return np.arange(n, dtype=np.int32)
    ln = _lengths(xyz, e)
    nz = ln > 0
    lt = ln[nz].mean() if nz.any() else 1.0
    F = np.column_stack([e[:, 0], e[:, 1], e[:, 1]]).astype(np.int32)
    r = mf.sparsify(xyz, faces=F, graph="mesh_edges", alpha=alpha_abs / lt ** 4, merge=merge, threads=threads)
    if abs(r.scale - lt) > 1e-9 * lt:
        raise RuntimeError(f"tile graph scale {lt} differs from the core's {r.scale}")
    return r.labels


def _parts(xyz, gidx, labels, e, L):
    """Per part: representative (global index of the point nearest its mean), size, mean, data
    term sum |x - mean|^2, weight of the graph edges inside it."""
    n_parts = int(labels.max()) + 1 if len(labels) else 0
    size = np.bincount(labels, minlength=n_parts)
    mean = np.column_stack([np.bincount(labels, xyz[:, c], n_parts) for c in range(3)]) / np.maximum(size, 1)[:, None]
    d2 = ((xyz - mean[labels]) ** 2).sum(1)
    data = np.bincount(labels, d2, n_parts)
    order = np.lexsort((gidx, d2, labels))
    start = np.ones(len(order), bool)  # first point of each part in the order (none if the tile is empty)
    start[1:] = labels[order][1:] != labels[order][:-1]
    first = order[start]
    rep = np.empty(n_parts, np.int64)
    rep[labels[first]] = gidx[first]
    inside = labels[e[:, 0]] == labels[e[:, 1]]
    intra = np.bincount(labels[e[inside, 0]], _weights(_lengths(xyz, e[inside]), L), n_parts)
    return dict(rep=rep, size=size, mean=mean, data=data, intra=intra)


def _keep(labels, inner, e, free_edge_mask=None):
    """Parts all of whose points are inner and that have no graph edge to a non-inner point
    (``free_edge_mask`` limits the edges considered, e.g. to edges among free points)."""
    n_parts = int(labels.max()) + 1 if len(labels) else 0
    outside = np.bincount(labels[~inner], minlength=n_parts) > 0
    cross = inner[e[:, 0]] != inner[e[:, 1]]
    if free_edge_mask is not None:
        cross &= free_edge_mask
    touch = np.zeros(n_parts, bool)
    touch[labels[e[cross, 0]]] = True
    touch[labels[e[cross, 1]]] = True
    return ~(outside | touch)


def _concat(parts):
    keys = ("rep", "size", "mean", "data", "intra")
    if not parts:
        parts = [dict(rep=np.zeros(0, np.int64), size=np.zeros(0, np.int64), mean=np.zeros((0, 3)),
                      data=np.zeros(0), intra=np.zeros(0))]
    out = {k: np.concatenate([p[k] for p in parts]) for k in keys}
    out["rep"], out["size"] = out["rep"].astype(np.int64), out["size"].astype(np.int64)
    return out


# ---------------------------------------------------------------- tasks

def bucket_task(path, base, start, n, grid: Grid, scratch, chunk_id):
    """Reads points [start, start + n) of one file and writes, for every tile whose core or halo
    holds some of them, their coordinates and global indices."""
    xyz = lidar.read_xyz(path, start, n)
    gidx = np.arange(base + start, base + start + n, dtype=np.int64)
    counts = np.zeros(grid.count, np.int64)
    core = np.bincount(grid.core_of(xyz), minlength=grid.count)
    for t in range(grid.count):
        m = grid.in_region(xyz, t)
        counts[t] = int(m.sum())
        if counts[t]:
            d = Path(scratch, "bucket", str(t))
            d.mkdir(parents=True, exist_ok=True)
            _save(d / f"{chunk_id:08d}.npz", xyz=xyz[m], gidx=gidx[m])
    return dict(region=counts, core=core, rss=_rss())


def _region(scratch, t):
    d = Path(scratch, "bucket", str(t))
    files = sorted(d.glob("*.npz")) if d.is_dir() else []
    if not files:
        return np.zeros((0, 3)), np.zeros(0, np.int64)
    arrs = [np.load(f) for f in files]
    return np.concatenate([a["xyz"] for a in arrs]), np.concatenate([a["gidx"] for a in arrs])


def _tile_graph(scratch, t, grid, k):
    xyz, gidx = _region(scratch, t)
    core = grid.core_of(xyz) == t
    # The graph of a tile is built once per bucketing (the scale or search pass, then pass 1 read
    # it): it lives in the bucket folder, which a re-bucketing with a wider halo removes. Its name
    # says the halo too: a task of the failed narrower attempt that was still running when the
    # folder was removed (cancel does not stop a running task) may write its graph afterwards, and
    # the wider attempt must not read it (the likely cause of one run in which a reused scratch
    # folder gave other representatives than a fresh one).
    cached = Path(scratch, "bucket", "graph", f"{t}_{k}_{float(grid.halo)!r}.npz")
    if cached.exists():
        with np.load(cached) as a:
            return xyz, gidx, core, a["e"].astype(np.int64)
    e, kdist = _knn_edges(xyz, k)
    # the edges at the core are those of the whole cloud when the kNN balls of the core points and
    # of their neighbours lie inside the region (the cloud's outer boundary needs no room)
    x0, y0, x1, y1 = grid.cell(t)
    lo, hi = grid.bounds
    inf = np.inf
    room = np.minimum.reduce([
        np.where(x0 - grid.halo <= lo[0], inf, xyz[:, 0] - (x0 - grid.halo)),
        np.where(x1 + grid.halo >= hi[0], inf, (x1 + grid.halo) - xyz[:, 0]),
        np.where(y0 - grid.halo <= lo[1], inf, xyz[:, 1] - (y0 - grid.halo)),
        np.where(y1 + grid.halo >= hi[1], inf, (y1 + grid.halo) - xyz[:, 1])])
    need = core.copy()
    near = core[e[:, 0]] | core[e[:, 1]]
    need[e[near, 0]] = True
    need[e[near, 1]] = True
    bad = need & (kdist > room)
    if bad.any():
        needed = 2 * float(kdist[need].max())
        raise HaloError(f"tile {t}: the halo ({grid.halo:g}) is too narrow for the kNN graph at the tile's border "
                        f"(neighbours up to {kdist[need].max():g} away); give a halo of {needed:.3g} or more", needed)
    cached.parent.mkdir(parents=True, exist_ok=True)
    _save(cached, e=e.astype(np.int32 if len(xyz) < 2**31 else np.int64))
    return xyz, gidx, core, e


def stats_task(scratch, t, grid: Grid, k):
    """Sum and number of the nonzero kNN edge lengths owned by tile t (the edge's smaller global
    index is in its core), for the global L."""
    xyz, gidx, core, e = _tile_graph(scratch, t, grid, k)
    own = _owned(gidx, core, e)
    ln = _lengths(xyz, e[own])
    return dict(sum=float(ln[ln > 0].sum()), n=int((ln > 0).sum()), rss=_rss())


def _owned(gidx, core, e):
    a, b = e[:, 0], e[:, 1]
    lo_is_a = gidx[a] < gidx[b]
    return np.where(lo_is_a, core[a], core[b])


def search_task(scratch, t, grid: Grid, k, alphas_abs, merge, threads):
    """Estimated output counts of tile t at several absolute alphas (a part counts by the share of
    its points in the core), and the tile's share of L."""
    xyz, gidx, core, e = _tile_graph(scratch, t, grid, k)
    own = _owned(gidx, core, e)
    ln = _lengths(xyz, e[own])
    est = []
    for a in alphas_abs:
        lab = _solve(xyz, e, a, merge, threads)
        size = np.bincount(lab)
        est.append(float((core / size[lab]).sum()))
    return dict(est=est, sum=float(ln[ln > 0].sum()), n=int((ln > 0).sum()), rss=_rss())


def pilot_task(scratch, t, grid: Grid, share, merge, threads):
    """The first guess of the global search: the core's own target search on tile t's core for
    its share of the target; returned as an absolute alpha."""
    import meshfilters as mf
    xyz, _ = _region(scratch, t)
    sub = xyz[grid.core_of(xyz) == t]
    want = min(len(sub) - 1, max(2, int(round(share * len(sub)))))
    r = mf.sparsify(sub, target_points=want, threads=threads, merge=merge)
    return r.alpha * r.scale ** 4


def pass1_task(scratch, t, grid: Grid, k, alpha_abs, L, merge, threads):
    marker = os.environ.get(KILL_ONCE_ENV)
    if marker and t == 0 and not os.path.exists(marker):
        Path(marker).write_text("killed")
        os.kill(os.getpid(), signal.SIGKILL)
    xyz, gidx, core, e = _tile_graph(scratch, t, grid, k)
    lab = _solve(xyz, e, alpha_abs, merge, threads)
    kept = _keep(lab, core, e)
    p = _parts(xyz, gidx, lab, e, L)
    keep_pts = core & kept[lab]
    # the total edge weight owned here (for J0's cut term = total - inside parts)
    own = _owned(gidx, core, e)
    w_total = float(_weights(_lengths(xyz, e[own]), L).sum())
    free = core & ~keep_pts
    fe = e[free[e[:, 0]] | free[e[:, 1]]]
    out = Path(scratch, "p1")
    out.mkdir(exist_ok=True)
    _save(out / f"{t}.npz", **{k2: v[kept] for k2, v in p.items()}, free_gidx=gidx[free], free_xyz=xyz[free],
          edges=np.column_stack([gidx[fe[:, 0]], gidx[fe[:, 1]]]))
    return dict(kept=int(kept.sum()), free=int(free.sum()), core=int(core.sum()), w_total=w_total, rss=_rss())


def _free_points(files, box=None):
    """Freed points (global index, xyz) and their edges (global index pairs) from earlier passes'
    files, limited to a box (x0, y0, x1, y1) when given; edges kept when both ends are loaded."""
    g, x, ed = [], [], []
    for f in files:
        a = np.load(f)
        m = np.ones(len(a["free_gidx"]), bool) if box is None else (
            (a["free_xyz"][:, 0] >= box[0]) & (a["free_xyz"][:, 0] < box[2]) &
            (a["free_xyz"][:, 1] >= box[1]) & (a["free_xyz"][:, 1] < box[3]))
        g.append(a["free_gidx"][m])
        x.append(a["free_xyz"][m])
        ed.append(a["edges"])
    gidx = np.concatenate(g) if g else np.zeros(0, np.int64)
    xyz = np.concatenate(x) if x else np.zeros((0, 3))
    order = np.argsort(gidx, kind="stable")
    gidx, xyz = gidx[order], xyz[order]
    edges = np.concatenate(ed) if ed else np.zeros((0, 2), np.int64)
    if len(gidx) == 0 or len(edges) == 0:
        return gidx, xyz, np.zeros((0, 2), np.int64)
    a = np.searchsorted(gidx, edges[:, 0]).clip(0, len(gidx) - 1)
    b = np.searchsorted(gidx, edges[:, 1]).clip(0, len(gidx) - 1)
    ok = (gidx[a] == edges[:, 0]) & (gidx[b] == edges[:, 1])
    a, b = a[ok], b[ok]
    n = len(gidx)
    key = np.unique(np.minimum(a, b) * n + np.maximum(a, b))
    return gidx, xyz, np.column_stack([key // n, key % n])


def pass2_task(scratch, t, grid2: Grid, grid1: Grid, alpha_abs, L, merge, threads):
    """Tile t of the shifted grid: re-solves the freed points of its region (their graph only)."""
    x0, y0, x1, y1 = grid2.cell(t)
    h = grid2.halo
    box = (x0 - h, y0 - h, x1 + h, y1 + h)
    files = [Path(scratch, "p1", f"{s}.npz") for s in range(grid1.count)
             if _overlap(grid1.cell(s), box)]
    gidx, xyz, e = _free_points([f for f in files if f.exists()], box)
    out = Path(scratch, "p2")
    out.mkdir(exist_ok=True)
    if len(gidx) == 0:
        _save(out / f"{t}.npz", **_concat([]), free_gidx=gidx, free_xyz=xyz, edges=np.zeros((0, 2), np.int64))
        return dict(kept=0, free=0, rss=_rss())
    core = grid2.core_of(xyz) == t
    lab = _solve(xyz, e, alpha_abs, merge, threads)
    kept = _keep(lab, core, e)
    p = _parts(xyz, gidx, lab, e, L)
    free = core & ~kept[lab]
    fe = e[free[e[:, 0]] | free[e[:, 1]]]
    _save(out / f"{t}.npz", **{k2: v[kept] for k2, v in p.items()}, free_gidx=gidx[free], free_xyz=xyz[free],
          edges=np.column_stack([gidx[fe[:, 0]], gidx[fe[:, 1]]]))
    return dict(kept=int(kept.sum()), free=int(free.sum()), rss=_rss())


def _overlap(a, b):
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def pass3_task(scratch, n2, alpha_abs, L, merge, threads):
    """Everything still free, in one solve (separate blobs: the core solves each component)."""
    gidx, xyz, e = _free_points([Path(scratch, "p2", f"{s}.npz") for s in range(n2)])
    if len(gidx) == 0:
        _save(Path(scratch, "p3.npz"), **_concat([]))
        return dict(kept=0, free=0, rss=_rss())
    lab = _solve(xyz, e, alpha_abs, merge, threads)
    p = _parts(xyz, gidx, lab, e, L)
    _save(Path(scratch, "p3.npz"), **p)
    return dict(kept=len(p["rep"]), free=len(gidx), rss=_rss())


def write_task(sources, scratch, n1, n2, out, header_path, representative):
    """Gathers the parts of all passes and writes the output file (attributes of the
    representatives; their coordinates replaced by the part means for representative="mean")."""
    files = [Path(scratch, "p1", f"{s}.npz") for s in range(n1)] + \
            [Path(scratch, "p2", f"{s}.npz") for s in range(n2)] + [Path(scratch, "p3.npz")]
    parts = []
    for f in files:
        a = np.load(f)
        parts.append({k: a[k] for k in ("rep", "size", "mean", "data", "intra")})
    p = _concat(parts)
    order = np.argsort(p["rep"], kind="stable")
    p = {k: v[order] for k, v in p.items()}
    if out is not None:
        info = lidar.check_lidar(header_path)
        lidar.copy_records(sources, p["rep"], out, info.header, xyz=p["mean"] if representative == "mean" else None)
    p["rep_xyz"] = _rep_xyz(sources, p["rep"]) if representative == "nearest_input" else p["mean"]
    return p, _rss()


# ---------------------------------------------------------------- driver (client side: headers only)

def plan_grid(infos, tiles, halo=None) -> Grid:
    mins = np.min([i.mins for i in infos], axis=0)
    maxs = np.max([i.maxs for i in infos], axis=0)
    nx, ny = tiles
    ext = np.maximum(maxs[:2] - mins[:2], 1e-9)
    sx, sy = ext[0] / nx * (1 + 1e-9), ext[1] / ny * (1 + 1e-9)
    h = 0.2 * min(sx, sy) if halo is None else float(halo)
    return Grid(float(mins[0]), float(mins[1]), float(sx), float(sy), int(nx), int(ny), h,
                ((float(mins[0]), float(mins[1])), (float(maxs[0]), float(maxs[1]))))


def shifted(grid: Grid) -> Grid:
    """The pass-2 grid: cells centred on the pass-1 grid's corners."""
    return Grid(grid.x0 - grid.sx / 2, grid.y0 - grid.sy / 2, grid.sx, grid.sy, grid.nx + 1, grid.ny + 1, grid.halo,
                grid.bounds)


def parse_tiles(text) -> tuple:
    """'16' (a square grid, 4 x 4), '8x4' or (8, 4)."""
    if isinstance(text, (tuple, list)):
        nx, ny = (int(v) for v in text)
    else:
        s = str(text).lower().strip()
        if "x" in s:
            nx, ny = (int(v) for v in s.split("x"))
        else:
            n = int(s)
            r = int(round(np.sqrt(n)))
            if r * r != n:
                raise ValueError(f"--tiles {n}: give a square number (4, 16, 64) or NXxNY (e.g. 8x4)")
            nx = ny = r
    if nx < 1 or ny < 1:
        raise ValueError("tiles must be at least 1 x 1")
    return nx, ny


def _run(client, fn, args_list, desc, progress, retries):
    """Submits one task per argument tuple, shows tiles done, and stops at the first error (a bad
    halo or file fails every tile alike: no point waiting for the others)."""
    from distributed import as_completed
    futs = [client.submit(fn, *a, retries=retries, pure=False) for a in args_list]
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(futs), desc=desc, unit="tile", leave=False)
    try:
        for f in as_completed(futs):
            if f.status == "error":
                exc = f.exception()
                client.cancel(futs)
                raise exc
            if bar:
                bar.update(1)
    finally:
        if bar:
            bar.close()
    return client.gather(futs)


def _check_memory(client, region_counts):
    info = client.scheduler_info()["workers"]
    limits = [w.get("memory_limit") or 0 for w in info.values()]
    limit = min(limits) if limits and all(limits) else 0
    biggest = int(np.max(region_counts)) if len(region_counts) else 0
    need = WORKER_BASE + biggest * BYTES_PER_POINT
    if limit and need > 0.7 * limit:
        raise MemoryError(f"the largest tile has {biggest:,} points with its halo, about "
                          f"{need / 2**30:.1f} GiB to solve, over 70 % of the worker memory "
                          f"limit ({limit / 2**30:.1f} GiB): use more tiles (e.g. --tiles "
                          f"{int(np.ceil(np.sqrt(len(region_counts) * biggest * BYTES_PER_POINT / (0.5 * limit))))**2})")


def sparsify_tiled(paths, out=None, *, client=None, tiles=(4, 4), alpha=None, target_points=0,
                   representative="mean", halo=None, k=8, merge=True, workers=2,
                   memory_limit="auto", scratch=None, progress=True, retries=1, threads=1,
                   chunk=lidar.CHUNK) -> TiledResult:
    """Weighted-l0 Cut Pursuit (part means) of LAS/LAZ files on a dask.distributed cluster.

    paths          a LAS/LAZ path or a list of them (one cloud; global indices in this order)
    out            the output .las/.laz (header, VLRs, CRS and attributes of the first input), or None
    client         a dask.distributed.Client; None starts a LocalCluster of ``workers`` processes
                   (one thread each, ``memory_limit`` each) for this call
    tiles          (nx, ny), 'NXxNY' or a square number
    alpha          dimensionless alpha of ``meshfilters.sparsify`` (the same problem, global scale)
    target_points  instead of alpha: a global search so the whole output has this many points (1 %)
    representative "nearest_input" (records of input points) or "mean" (their coordinates replaced
                   by the part means)
    halo           halo width in the cloud's units (default 0.2 of the smaller tile side)
    scratch        folder the workers share for intermediate files (default: a temporary folder,
                   removed at the end); its bucket/, p1/, p2/ and p3.npz are overwritten
    """
    t0 = time.time()
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    paths = [str(p) for p in paths]
    if not paths:
        raise ValueError("give at least one LAS/LAZ file")
    if (alpha is None) == (not target_points):
        raise ValueError("give either alpha or target_points")
    if alpha is not None and not (np.isfinite(alpha) and alpha >= 0):
        raise ValueError(f"alpha must be a finite number >= 0, got {alpha}")
    if representative not in ("nearest_input", "mean"):
        raise ValueError(f"representative must be 'nearest_input' or 'mean', got {representative!r}")
    infos = [lidar.check_lidar(p) for p in paths]  # every file checked before any work
    lidar.check_compatible(infos)
    total = sum(i.count for i in infos)
    if total < 2:
        raise ValueError(f"the input has {total} points; give at least two")
    if target_points and not (0 < target_points <= total):
        raise ValueError(f"target_points must be in [1, {total}] (the input's point count), got {target_points}")
    grid = plan_grid(infos, parse_tiles(tiles), halo)
    own_scratch = scratch is None
    scratch = Path(tempfile.mkdtemp(prefix="mf-tiles-") if own_scratch else scratch)
    scratch.mkdir(parents=True, exist_ok=True)
    own_client = client is None
    cluster = None
    if own_client:
        from distributed import Client, LocalCluster
        cluster = LocalCluster(n_workers=int(workers), threads_per_worker=1, processes=True,
                               memory_limit=memory_limit, dashboard_address=None)
        client = Client(cluster)
    try:
        for attempt in range(3):
            # a scratch folder given by the caller may hold an earlier call's buckets and graphs
            shutil.rmtree(scratch / "bucket", ignore_errors=True)
            try:
                return _pipeline(client, paths, infos, total, grid, out, alpha, target_points, representative,
                                 k, merge, scratch, progress, retries, threads, chunk, t0)
            except HaloError as e:
                if halo is not None or attempt == 2:
                    raise
                # the default halo was too narrow for sparse parts of this cloud: bucket again, wider
                grid = replace(grid, halo=1.25 * e.needed)
    finally:
        if own_client:
            client.close()
            cluster.close()
        if own_scratch:
            shutil.rmtree(scratch, ignore_errors=True)


def _pipeline(client, paths, infos, total, grid, out, alpha, target_points, representative, k, merge,
              scratch, progress, retries, threads, chunk, t0):
    rss = []
    jobs, base = [], 0
    for p, info in zip(paths, infos):
        for s, n in lidar.chunk_ranges(info.count, chunk):
            jobs.append((p, base, s, n, grid, str(scratch), len(jobs)))
        base += info.count
    b = _run(client, bucket_task, jobs, "reading chunks", progress, retries)
    rss += [r["rss"] for r in b]
    region = np.sum([r["region"] for r in b], axis=0)
    _check_memory(client, region)
    T = [t for t in range(grid.count) if region[t] > 0]
    searched = []
    if target_points:
        alpha_abs, L, searched = _search(client, grid, T, scratch, k, merge, threads, target_points, total,
                                         progress, retries, rss)
        alpha = alpha_abs / L ** 4
    else:
        st = _run(client, stats_task, [(str(scratch), t, grid, k) for t in T], "scale", progress, retries)
        rss += [r["rss"] for r in st]
        L = sum(r["sum"] for r in st) / max(1, sum(r["n"] for r in st))
        alpha_abs = alpha * L ** 4
    p1 = _run(client, pass1_task, [(str(scratch), t, grid, k, alpha_abs, L, merge, threads) for t in range(grid.count)],
              "tiles", progress, retries)
    rss += [r["rss"] for r in p1]
    g2 = shifted(grid)
    p2 = _run(client, pass2_task, [(str(scratch), t, g2, grid, alpha_abs, L, merge, threads) for t in range(g2.count)],
              "border tiles", progress, retries)
    rss += [r["rss"] for r in p2]
    p3 = client.submit(pass3_task, str(scratch), g2.count, alpha_abs, L, merge, threads, retries=retries,
                       pure=False).result()
    rss.append(p3["rss"])
    parts, wrss = client.submit(write_task, paths, str(scratch), grid.count, g2.count, out, paths[0],
                                representative, retries=retries, pure=False).result()
    rss.append(wrss)
    w_total = sum(r["w_total"] for r in p1)
    J_abs = 0.5 * parts["data"].sum() + alpha_abs * (w_total - parts["intra"].sum())
    if int(parts["size"].sum()) != total:
        raise RuntimeError(f"tiled passes covered {int(parts['size'].sum())} of {total} points")
    count = len(parts["rep"])
    msg = ""
    if target_points and abs(count - target_points) > 0.01 * target_points:
        msg = (f"target {target_points} missed: {count} points ({100 * (count / target_points - 1):+.2f} %) at "
               f"alpha {alpha:g}; the search's estimate was {searched[-1][1]:.0f}")
    return TiledResult(count=count, representatives=parts["rep"], points=parts["rep_xyz"], sizes=parts["size"],
                       alpha=float(alpha), alpha_abs=float(alpha_abs), scale=float(L), energy=float(J_abs / L ** 2),
                       rms=float(np.sqrt(parts["data"].sum() / total)),
                       freed=(sum(r["free"] for r in p1) / total, p3["free"] / total), tiles=grid.count,
                       seconds=time.time() - t0, peak_rss=int(max(rss)),
                       largest_tile=int(region.max()), searched=searched, message=msg)


def _rep_xyz(paths, rep):
    """Coordinates of the (few) representatives, read by chunk."""
    out = np.zeros((len(rep), 3))
    base = 0
    for p in paths:
        info = lidar.check_lidar(p)
        lo, hi = np.searchsorted(rep, [base, base + info.count])
        for s, n in lidar.chunk_ranges(info.count):
            a, b = np.searchsorted(rep[lo:hi] - base, [s, s + n])
            if a < b:
                xyz = lidar.read_xyz(p, s, n)
                out[lo + a:lo + b] = xyz[rep[lo + a:lo + b] - base - s]
        base += info.count
    return out


def _search(client, grid, T, scratch, k, merge, threads, target, total, progress, retries, rss):
    """Global alpha for ``target`` points: tiles report estimated counts at several absolute alphas,
    summed, interpolated in log-log. The first guess from the core's own search on one tile."""
    guess = client.submit(pilot_task, str(scratch), T[len(T) // 2], grid, target / total, merge, threads,
                          retries=retries, pure=False).result()
    seen = {}
    L = None

    def evaluate(alphas):
        nonlocal L
        res = _run(client, search_task, [(str(scratch), t, grid, k, alphas, merge, threads) for t in T],
                   "alpha search", progress, retries)
        rss.extend(x["rss"] for x in res)
        L = sum(x["sum"] for x in res) / max(1, sum(x["n"] for x in res))
        for j, a in enumerate(alphas):
            seen[a] = sum(x["est"][j] for x in res)

    evaluate([guess / 2, guess, guess * 2])
    for _ in range(8):
        a_sorted = sorted(seen)
        best = min(a_sorted, key=lambda a: abs(seen[a] - target))
        if abs(seen[best] - target) <= 0.002 * target:
            break
        above = [a for a in a_sorted if seen[a] > target]
        below = [a for a in a_sorted if seen[a] <= target]
        if not above:
            evaluate([a_sorted[0] / 4])
            continue
        if not below:
            evaluate([a_sorted[-1] * 4])
            continue
        lo, hi = max(above), min(below)  # count falls with alpha
        if hi / lo < 1.002:
            break
        f = (np.log(target) - np.log(seen[lo])) / (np.log(seen[hi]) - np.log(seen[lo]))
        evaluate([float(np.exp(np.log(lo) + np.clip(f, 0.05, 0.95) * (np.log(hi) - np.log(lo))))])
    best = min(seen, key=lambda a: abs(seen[a] - target))
    return best, L, [(a / L ** 4, seen[a]) for a in sorted(seen)]
