"""Compare two triangle meshes or point clouds, metric by metric, against tolerances.

    report = diff_meshes("golden/out.ply", "build/out.ply", {"hausdorff": 1e-5})
    report.ok, report.failures, report.to_table(), report.to_dict(), report.to_junit("d.xml")

Every length is divided by the bounding-box diagonal of the *expected* mesh, so a tolerance
of 1e-4 means "one ten-thousandth of the model size" whatever the units. Every metric is a
"lower is better" number checked as ``value <= tolerance``; metrics without a tolerance are
reported but not checked. A metric that cannot be computed for these inputs (say, normal
angles when the connectivity differs) has the value None and fails only when a tolerance
was asked for it (the built-in defaults are then dropped). Distances are point-to-surface
(the core's AABB tree, parallel) from the vertices and face centroids of one mesh to the triangles of the
other, point-to-point for point clouds (a cloud against a mesh: cloud points to the
surface, mesh samples to the nearest point).
"""
from __future__ import annotations

import math
import re
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .mesh_files import Mesh, MeshIOError, as_mesh

__all__ = ["METRICS", "DEFAULT_TOLERANCES", "Metric", "Failure", "DiffReport", "diff_meshes",
           "parse_tolerance", "merge_tolerances"]

#: name -> (unit, description). Lengths are relative to the expected bounding-box diagonal.
METRICS = {
    "vertex_count": ("count", "|change| of the number of vertices"),
    "face_count": ("count", "|change| of the number of faces"),
    "hausdorff": ("diag", "symmetric Hausdorff distance"),
    "hausdorff_e2a": ("diag", "largest distance expected -> actual"),
    "hausdorff_a2e": ("diag", "largest distance actual -> expected"),
    "rms": ("diag", "symmetric RMS (Chamfer) distance"),
    "rms_e2a": ("diag", "RMS distance expected -> actual"),
    "rms_a2e": ("diag", "RMS distance actual -> expected"),
    "vertex_displacement": ("diag", "largest per-vertex displacement (same vertex order)"),
    "normal_angle_mean": ("deg", "mean face-normal angle (same connectivity)"),
    "normal_angle_max": ("deg", "largest face-normal angle (same connectivity)"),
    "bbox": ("diag", "largest change of a bounding-box corner coordinate"),
    "volume": ("ratio", "relative change of the enclosed volume (closed meshes)"),
    "boundary_loops": ("count", "|change| of the number of boundary loops"),
    "components": ("count", "|change| of the number of connected components"),
    "non_manifold_edges": ("count", "|change| of the number of non-manifold edges"),
}

#: Checked when nothing else is said: same counts and topology, geometry equal up to
#: float32 storage round-off.
DEFAULT_TOLERANCES = {"vertex_count": 0, "face_count": 0, "hausdorff": 1e-6, "rms": 1e-6,
                      "boundary_loops": 0, "components": 0, "non_manifold_edges": 0}


@dataclass
class Metric:
    """One metric: value (None when not applicable, see note), the two sides' values when
    the metric compares a property of each mesh, and the tolerance it was checked against."""

    name: str
    value: float | None
    tolerance: float | None = None
    expected: float | None = None
    actual: float | None = None
    note: str = ""

    @property
    def checked(self) -> bool:
        return self.tolerance is not None

    @property
    def passed(self) -> bool:
        if self.tolerance is None:
            return True
        return self.value is not None and self.value <= self.tolerance

    @property
    def unit(self) -> str:
        return METRICS[self.name][0]

    @property
    def description(self) -> str:
        return METRICS[self.name][1]


@dataclass
class Failure:
    metric: str
    value: float | None
    tolerance: float
    reason: str

    def __str__(self) -> str:
        return self.reason


@dataclass
class DiffReport:
    """The result of :func:`diff_meshes`."""

    expected_name: str
    actual_name: str
    diagonal: float
    counts: dict
    metrics: dict = field(default_factory=dict)
    timings: dict = field(default_factory=dict)
    #: distance of each actual vertex to the expected mesh (absolute units), for pictures
    actual_vertex_distance: np.ndarray | None = field(default=None, repr=False)
    #: the actual mesh as read
    actual_mesh: Mesh | None = field(default=None, repr=False)

    @property
    def failures(self) -> list[Failure]:
        out = []
        for m in self.metrics.values():
            if m.passed:
                continue
            if m.value is None:
                why = f"{m.name} could not be computed ({m.note}) but has tolerance {_fmt(m.tolerance)}"
            else:
                why = f"{m.name} = {_fmt(m.value)} > tolerance {_fmt(m.tolerance)} ({m.description})"
            out.append(Failure(m.name, m.value, m.tolerance, why))
        return out

    @property
    def ok(self) -> bool:
        return all(m.passed for m in self.metrics.values())

    def summary(self) -> str:
        """One line: 'OK ...' or 'FAIL: metric value > tol; ...'."""
        fails = self.failures
        if not fails:
            n = sum(m.checked for m in self.metrics.values())
            return f"OK: {self.actual_name} matches {self.expected_name} ({n} metrics within tolerance)"
        return f"FAIL: {self.actual_name} vs {self.expected_name}: " + "; ".join(
            f"{f.metric} {_fmt(f.value) if f.value is not None else 'n/a'} > {_fmt(f.tolerance)}"
            for f in fails)

    def to_dict(self) -> dict:
        """The report as JSON-safe data: a non-finite number becomes None, and its path and
        value are listed under "non_finite" (JSON has no Infinity or NaN)."""
        return _json_safe(self._dict())

    def _dict(self) -> dict:
        return {
            "ok": self.ok,
            "expected": self.expected_name,
            "actual": self.actual_name,
            "bbox_diagonal": self.diagonal,
            "counts": dict(self.counts),
            "metrics": {m.name: {"value": m.value, "tolerance": m.tolerance, "ok": m.passed,
                                 "unit": m.unit, "expected": m.expected, "actual": m.actual,
                                 "note": m.note} for m in self.metrics.values()},
            "failures": [{"metric": f.metric, "value": f.value, "tolerance": f.tolerance,
                          "reason": f.reason} for f in self.failures],
            "timings_s": {k: round(v, 6) for k, v in self.timings.items()},
        }

    def to_table(self) -> str:
        c = self.counts
        head = [f"expected: {self.expected_name}  ({c['expected_vertices']} vertices, "
                f"{c['expected_faces']} faces)",
                f"actual:   {self.actual_name}  ({c['actual_vertices']} vertices, "
                f"{c['actual_faces']} faces)",
                f"lengths relative to the expected bounding-box diagonal {_fmt(self.diagonal)}", ""]
        rows = [("metric", "value", "tolerance", "status", "expected", "actual", "unit")]
        for m in self.metrics.values():
            status = ("ok" if m.passed else "FAIL") if m.checked else "-"
            rows.append((m.name, "n/a" if m.value is None else _fmt(m.value),
                         "-" if m.tolerance is None else _fmt(m.tolerance), status,
                         "" if m.expected is None else _fmt(m.expected),
                         "" if m.actual is None else _fmt(m.actual),
                         m.unit + (f"  ({m.note})" if m.note else "")))
        widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]) - 1)]
        lines = ["  ".join(v.ljust(w) if i in (0, 3) else v.rjust(w)
                           for i, (v, w) in enumerate(zip(r[:-1], widths))) + "  " + r[-1]
                 for r in rows]
        lines.insert(1, "-" * max(len(x) for x in lines))
        return "\n".join(head + lines + ["", self.summary()])

    def to_junit(self, path=None, suite: str = "meshfilters.diff") -> str:
        """Write (when ``path`` is given) and return a JUnit XML document: one test case per
        checked metric, named ``<metric>``, class ``<suite>.<actual file name, dots as _>``."""
        checked = [m for m in self.metrics.values() if m.checked]
        fails = {f.metric: f for f in self.failures}
        total = sum(self.timings.values())
        root = ET.Element("testsuites")
        xml = _xml_safe
        ts = ET.SubElement(root, "testsuite", name=suite, tests=str(len(checked)),
                           failures=str(len(fails)), errors="0", skipped="0",
                           time=f"{total:.3f}")
        props = ET.SubElement(ts, "properties")
        for k, v in (("expected", self.expected_name), ("actual", self.actual_name),
                     ("bbox_diagonal", _fmt(self.diagonal))):
            ET.SubElement(props, "property", name=k, value=xml(v))
        classname = xml(f"{suite}.{Path(self.actual_name).name.replace('.', '_')}")
        for m in checked:
            tc = ET.SubElement(ts, "testcase", classname=classname, name=m.name,
                               time=f"{self.timings.get(_TIMING_OF.get(m.name, ''), 0.0):.3f}")
            if m.name in fails:
                f = fails[m.name]
                el = ET.SubElement(tc, "failure", message=xml(f.reason), type="ToleranceExceeded")
                el.text = xml(f.reason)
        ET.SubElement(ts, "system-out").text = xml(self.to_table())
        ET.indent(root)
        text = ET.tostring(root, encoding="unicode", xml_declaration=True) + "\n"
        if path is not None:
            from .mesh_files import atomic_write

            atomic_write(path, text.encode("utf-8"))
        return text


_TIMING_OF = {"hausdorff": "distances", "hausdorff_e2a": "distances", "hausdorff_a2e": "distances",
              "rms": "distances", "rms_e2a": "distances", "rms_a2e": "distances",
              "normal_angle_mean": "normals", "normal_angle_max": "normals",
              "vertex_displacement": "displacement", "bbox": "bbox", "volume": "volume",
              "boundary_loops": "topology", "components": "topology",
              "non_manifold_edges": "topology"}


def _xml_safe(text: str) -> str:
    """Text XML 1.0 can hold: control characters (file names may have them) as \\xNN."""
    return _XML_BAD.sub(lambda m: f"\\x{ord(m.group()):02x}" if ord(m.group()) < 256
                        else f"\\u{ord(m.group()):04x}", str(text))


_XML_BAD = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")


def _json_safe(d: dict) -> dict:
    bad = {}

    def walk(x, where):
        if isinstance(x, dict):
            return {k: walk(v, f"{where}.{k}" if where else str(k)) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [walk(v, f"{where}[{i}]") for i, v in enumerate(x)]
        if isinstance(x, (float, np.floating)) and not math.isfinite(x):
            bad[where] = repr(float(x))
            return None
        return x

    out = walk(d, "")
    if bad:
        out["non_finite"] = {k: f"{v}: not representable in JSON, written as null" for k, v in bad.items()}
    return out


def _fmt(x) -> str:
    if x is None:
        return "n/a"
    if isinstance(x, (int, np.integer)) or (float(x).is_integer() and abs(x) < 1e15):
        return str(int(x))
    return f"{x:.4g}"


# ----------------------------------------------------------------------------- tolerances

def parse_tolerance(name: str, value) -> float | None:
    """A tolerance value: a number >= 0, or None / 'none' / 'off' to leave it unchecked.

    Raises ValueError naming the metric for unknown names and bad values."""
    if name not in METRICS:
        raise ValueError(f"unknown metric {name!r}; known: {', '.join(METRICS)}")
    if value is None or (isinstance(value, str) and value.strip().lower() in ("none", "off", "")):
        return None
    if isinstance(value, bool):
        raise ValueError(f"tolerance of {name} must be a number, got {value!r}")
    try:
        tol = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"tolerance of {name} must be a number, got {value!r}") from None
    if math.isnan(tol) or tol < 0:
        raise ValueError(f"tolerance of {name} must be >= 0, got {value!r}")
    return tol


def merge_tolerances(*layers) -> dict:
    """Later layers override earlier ones; a None value removes the check."""
    out = {}
    for layer in layers:
        for name, value in (layer or {}).items():
            out[name] = parse_tolerance(name, value)
    return {k: v for k, v in out.items() if v is not None}


# ----------------------------------------------------------------------------- the diff

# Long (about 110 lines): the report's measures in their order (scale, distances, per-vertex and
# per-face comparisons, topology); each is a few lines that read the earlier ones' results, so
# splitting it would pass most locals around.
def diff_meshes(expected, actual, tolerances=None, *, defaults: bool = True,
                parallel: bool = True) -> DiffReport:
    """Compare ``actual`` with ``expected`` (each a path, a Mesh or a ``(V, F)`` tuple; ``F``
    may be None for a point cloud).

    ``tolerances``: metric name -> maximum value (see METRICS); they override
    DEFAULT_TOLERANCES unless ``defaults`` is False; a None value unchecks a metric.
    ``parallel``: the distance queries on all idle processors (False: one thread); the
    result does not depend on it. Raises MeshIOError (a ValueError) when an input cannot be read or is invalid.
    """
    tol = merge_tolerances(DEFAULT_TOLERANCES if defaults else {}, tolerances)
    asked = set(merge_tolerances(tolerances))  # a default does not fail an n/a metric
    timings = {}
    t0 = time.perf_counter()
    E = _input(expected, "expected")
    A = _input(actual, "actual")
    timings["load"] = time.perf_counter() - t0
    lo, hi = E.V.min(axis=0), E.V.max(axis=0)
    extent = np.abs(hi - lo).max()
    diag = float(extent * np.linalg.norm((hi - lo) / extent)) if extent > 0 else 0.0  # no underflow at 1e-300
    if not diag > 0:
        raise MeshIOError(E.path or "expected", "degenerate: the bounding-box diagonal is zero "
                                                "(all vertices at one point)")
    counts = {"expected_vertices": E.n_vertices, "actual_vertices": A.n_vertices,
              "expected_faces": E.n_faces, "actual_faces": A.n_faces}
    report = DiffReport(E.path or "expected", A.path or "actual", diag, counts, timings=timings,
                        actual_mesh=A)
    metrics = report.metrics

    def put(name, value, expected_value=None, actual_value=None, note=""):
        limit = tol.get(name) if value is not None or name in asked else None
        metrics[name] = Metric(name, None if value is None else float(value), limit,
                               expected_value, actual_value, note)

    put("vertex_count", abs(A.n_vertices - E.n_vertices), E.n_vertices, A.n_vertices)
    put("face_count", abs(A.n_faces - E.n_faces), E.n_faces, A.n_faces)

    t = time.perf_counter()
    d_e2a, d_a2e, n_e_vertices_a2e = _distances(E, A, parallel)
    timings["distances"] = time.perf_counter() - t
    report.actual_vertex_distance = d_a2e[:n_e_vertices_a2e]
    h_e2a, h_a2e = float(d_e2a.max()) / diag, float(d_a2e.max()) / diag
    ms_e2a, ms_a2e = float(np.mean(d_e2a ** 2)), float(np.mean(d_a2e ** 2))
    put("hausdorff", max(h_e2a, h_a2e))
    put("hausdorff_e2a", h_e2a)
    put("hausdorff_a2e", h_a2e)
    put("rms", math.sqrt(0.5 * (ms_e2a + ms_a2e)) / diag)
    put("rms_e2a", math.sqrt(ms_e2a) / diag)
    put("rms_a2e", math.sqrt(ms_a2e) / diag)

    t = time.perf_counter()
    same_faces = (not E.is_cloud and not A.is_cloud and E.F.shape == A.F.shape
                  and np.array_equal(E.F, A.F))
    both_clouds = E.is_cloud and A.is_cloud
    if (same_faces or both_clouds) and E.n_vertices == A.n_vertices:
        put("vertex_displacement", np.sqrt(np.max(np.sum((A.V - E.V) ** 2, axis=1))) / diag,
            note="assumes the same point order" if both_clouds else "")
    elif E.is_cloud != A.is_cloud:
        put("vertex_displacement", None, note="point cloud against mesh")
    else:
        put("vertex_displacement", None, note="vertex counts differ" if E.n_vertices != A.n_vertices
            else "vertex order differs (faces differ)")
    timings["displacement"] = time.perf_counter() - t

    t = time.perf_counter()
    if same_faces:
        angle = _normal_angles(E.V, A.V, E.F)
        if angle.size:
            put("normal_angle_mean", angle.mean())
            put("normal_angle_max", angle.max())
        else:
            for name in ("normal_angle_mean", "normal_angle_max"):
                put(name, None, note="all faces degenerate")
    else:
        why = "point cloud" if (E.is_cloud or A.is_cloud) else "connectivity differs"
        for name in ("normal_angle_mean", "normal_angle_max"):
            put(name, None, note=why)
    timings["normals"] = time.perf_counter() - t

    t = time.perf_counter()
    a_lo, a_hi = A.V.min(axis=0), A.V.max(axis=0)
    put("bbox", max(np.abs(a_lo - lo).max(), np.abs(a_hi - hi).max()) / diag,
        float(diag), float(np.linalg.norm(a_hi - a_lo)), note="expected/actual: diagonals")
    timings["bbox"] = time.perf_counter() - t

    t = time.perf_counter()
    topo_e = None if E.is_cloud else _topology(E.F, E.n_vertices)
    topo_a = (None if A.is_cloud else topo_e if same_faces and E.n_vertices == A.n_vertices
              else _topology(A.F, A.n_vertices))
    for name in ("boundary_loops", "components", "non_manifold_edges"):
        if topo_e is None or topo_a is None:
            put(name, None, note="point cloud")
        else:
            put(name, abs(topo_a[name] - topo_e[name]), topo_e[name], topo_a[name])
    timings["topology"] = time.perf_counter() - t

    t = time.perf_counter()
    if topo_e is not None and topo_a is not None and topo_e["closed"] and topo_a["closed"]:
        vol_e, vol_a = _volume(E.V, E.F), _volume(A.V, A.F)
        if vol_e != 0:
            put("volume", abs(vol_a - vol_e) / abs(vol_e), vol_e, vol_a)
        else:
            put("volume", None, vol_e, vol_a, note="expected volume is zero")
    else:
        put("volume", None, note="point cloud" if topo_e is None or topo_a is None
            else "not both closed manifold")
    timings["volume"] = time.perf_counter() - t
    report.metrics = {name: metrics[name] for name in METRICS}
    return report


def _input(obj, name: str) -> Mesh:
    mesh = as_mesh(obj, name)
    if mesh.path is None and isinstance(obj, (str, Path)):
        mesh.path = str(obj)
    return mesh


# ----------------------------------------------------------------------------- metrics

def _require(module: str, package: str):
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise ImportError(f"the mesh diff needs {package}, a dependency of meshfilters that is "
                          f"missing here: pip install {package}") from None


def _samples(m: Mesh) -> np.ndarray:
    """Vertices, then face centroids: the points whose distance to the other mesh counts (the
    core's definition, which squared_distances_both_ways uses too)."""
    if m.is_cloud:
        return m.V
    from . import _core

    return _core.vertices_and_centroids(np.ascontiguousarray(m.V, dtype=np.float64),
                                        np.ascontiguousarray(m.F, dtype=np.int32))


def _distances(E: Mesh, A: Mesh, parallel: bool):
    """(d_e2a, d_a2e, #A vertices): absolute distances of each side's samples to the other."""
    if (E.V.shape == A.V.shape and np.array_equal(E.V, A.V)
            and E.n_faces == A.n_faces and (E.is_cloud or np.array_equal(E.F, A.F))):
        z = np.zeros(E.n_vertices + E.n_faces)
        return z, z.copy(), A.n_vertices  # identical: exactly zero
    threads = 0 if parallel else 1
    if not E.is_cloud and not A.is_cloud:  # both trees and both directions in one core call
        from . import _core

        sq_e, sq_a = _core.squared_distances_both_ways(
            *(np.ascontiguousarray(x, dtype=t) for x, t in
              ((E.V, np.float64), (E.F, np.int32), (A.V, np.float64), (A.F, np.int32))), threads)
        return np.sqrt(np.maximum(sq_e, 0.0)), np.sqrt(np.maximum(sq_a, 0.0)), A.n_vertices
    return _to(_samples(E), A, threads), _to(_samples(A), E, threads), A.n_vertices


def _to(P: np.ndarray, target: Mesh, threads: int) -> np.ndarray:
    """Distance of each point of P to target: its surface, or its points for a cloud. The
    core's tree: exact (libigl's AABB values to 3e-17 on the dragon), faster than libigl's on one
    thread, and parallel (libigl's Python queries hold the GIL); docs/benchmarks_diff.md."""
    if target.is_cloud:
        cKDTree = _require("scipy.spatial", "scipy").cKDTree
        d, _ = cKDTree(target.V).query(P, k=1, workers=-1 if threads == 0 else 1)
        return np.asarray(d, dtype=np.float64)
    from . import _core

    F = np.ascontiguousarray(target.F, dtype=np.int32)
    sq = _core.squared_distances_to_mesh(np.ascontiguousarray(P, dtype=np.float64),
                                         np.ascontiguousarray(target.V, dtype=np.float64), F, threads)
    return np.sqrt(np.maximum(sq, 0.0))


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product of two #N by 3 arrays (faster than np.cross)."""
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def _normal_angles(VE: np.ndarray, VA: np.ndarray, F: np.ndarray) -> np.ndarray:
    """Angle in degrees between corresponding face normals; degenerate faces left out."""
    from . import _core

    return _core.face_normal_angles_deg(np.ascontiguousarray(VE, dtype=np.float64),
                                        np.ascontiguousarray(VA, dtype=np.float64),
                                        np.ascontiguousarray(F, dtype=np.int32))


def _topology(F: np.ndarray, nv: int) -> dict:
    """Boundary loops, connected components (of the faces), non-manifold edges, closedness."""
    from . import _core

    return _core.topology_counts(np.ascontiguousarray(F, dtype=np.int32), nv)


def _volume(V: np.ndarray, F: np.ndarray) -> float:
    """Signed enclosed volume (divergence theorem), positive for outward-facing triangles."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(np.einsum("ij,ij->i", a, _cross(b, c)).sum() / 6.0)
