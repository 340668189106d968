"""What the file commands share: refusing outputs that would lose data before any work, and
carrying the input's attributes (colours, normals, quality, scalars) into the outputs."""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import numpy as np

from .mesh_files import KEEPS, Mesh, MeshIOError, check_outputs, lost, save
from .mesh_files.write import NEEDS_FACES


def add_output_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--force", action="store_true", help="allow an output to replace an input file")
    p.add_argument("--precision", choices=("input", "float", "double"), default="input",
                   help="coordinates of the outputs: as the input stored them (default), float or double")
    p.add_argument("--ascii", action="store_true", help="write PLY outputs as ascii (default binary)")


def quiet_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's last flush does not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):
        pass
    sys.stdout = open(os.devnull, "w")


def say(command: str, message) -> None:
    print(f"meshfilters {command}: {' '.join(str(message).split())}", file=sys.stderr)


def fail(command: str, message) -> int:
    say(command, message)
    return 2


def _ext(path) -> str:
    p = Path(path)
    ext = p.suffix.lower()
    return Path(p.stem).suffix.lower() if ext == ".gz" else ext


def refuse_early(inputs, outputs: dict, force: bool) -> None:
    """Raise MeshIOError before any work when an output names an input, or its format cannot
    hold what it is to receive. ``outputs``: (path, set of needs: "faces", "points",
    "vertex_scalars") pairs."""
    check_outputs(inputs, [p for p, _ in outputs], force)
    for path, needs in outputs:
        if not path:
            continue
        ext = _ext(path)
        keeps = KEEPS.get(ext)
        if keeps is None:
            if ext in (".gz", ""):
                raise MeshIOError(path, "no format extension (use e.g. .ply, .obj, .off, .stl, .xyz, .ply.gz)")
            continue  # another pymeshlab format: positions and faces
        if "points" in needs and ext in NEEDS_FACES:
            raise MeshIOError(path, f"{ext[1:].upper()} holds triangles only and this output is a point "
                                    f"cloud: use .ply, .xyz, .obj or .off")
        missing = [n for n in needs - {"points"} if n not in keeps]
        if missing:
            names = {"faces": "the faces", "vertex_scalars": "the per-vertex labels"}
            raise MeshIOError(path, f"{ext[1:].upper()} cannot hold {' and '.join(names.get(m, m) for m in missing)}"
                                    f": use .ply")
    if not force:
        for path, _ in outputs:
            if path and not Path(path).parent.exists():
                raise MeshIOError(path, f"folder {Path(path).parent} does not exist")


def write(command: str, path, mesh: Mesh, args) -> None:
    """Save, dropping with a warning the carried attributes the format cannot hold."""
    precision = getattr(args, "precision", "input")
    if precision != "input":
        mesh.precision = precision
    gone = lost(_ext(path), mesh)
    if gone:
        say(command, f"warning: {path}: {Path(path).suffix[1:].upper()} cannot hold "
                     f"{', '.join(gone)} of the input: left out (use .ply to keep them)")
    save(path, mesh, binary=not getattr(args, "ascii", False), drop=True)


def vertex_normals(V: np.ndarray, F: np.ndarray) -> np.ndarray:
    """Area-weighted unit vertex normals (zero for unused vertices)."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    n = np.cross(b - a, c - a)
    out = np.zeros_like(V)
    for k in range(3):
        np.add.at(out, F[:, k], n)
    length = np.linalg.norm(out, axis=1, keepdims=True)
    return np.divide(out, length, out=np.zeros_like(out), where=length > 0)


def moved(src: Mesh, V: np.ndarray, command: str) -> Mesh:
    """The input with new vertex positions: attributes kept, normals recomputed (and said)."""
    normals = None
    if src.normals is not None:
        normals = vertex_normals(V, src.F)
        say(command, "vertex normals recomputed from the moved vertices")
    return Mesh(V, src.F, normals, dict(src.vertex_scalars), None, src.vertex_colors, src.face_colors,
                dict(src.face_scalars), src.precision)


def parts(src: Mesh, points: np.ndarray, labels: np.ndarray, reps: np.ndarray, nearest: bool) -> Mesh:
    """One point per part with attributes: the representative's (nearest_input), or the part
    means (normals: the normalised mean of the part's normals); the core's part_attributes, as the
    plugin's new layer and the numpy fallback."""
    from . import _core

    labels = np.ascontiguousarray(labels, dtype=np.int32)
    reps = np.ascontiguousarray(reps, dtype=np.int32)

    def take(a, kind="scalar"):
        a = np.asarray(a, dtype=np.float64)
        out = _core.part_attributes(np.ascontiguousarray(a.reshape(len(a), -1)), kind, labels, reps, nearest)
        return out.reshape((len(reps),) + a.shape[1:])

    normals = None if src.normals is None else take(src.normals, "direction")
    colors = None if src.vertex_colors is None else take(src.vertex_colors, "color").astype(np.uint8)
    scalars = {k: take(v) for k, v in src.vertex_scalars.items()}
    return Mesh(np.asarray(points, dtype=np.float64), None, normals, scalars, None, colors, None, {},
                src.precision)
