"""Strict Wavefront OBJ reader, vectorised with numpy (no Python loop per line; numbers by the core).

Reads ``v x y z [r g b]``, ``vn``, ``f`` (polygons as fans, ``v``, ``v/t``, ``v//n``, ``v/t/n``
corners, negative indices relative to the line); skips texture coordinates, groups, materials
and smoothing lines. Side files (``mtllib``) are never opened: the materials are not needed for
geometry, and a material path may name a device or another user's file."""
from __future__ import annotations


import numpy as np

from .mesh import Mesh, MeshIOError, check_faces, check_finite
from .read_ply import triangulate

_WS = np.zeros(256, bool)
_WS[[9, 10, 11, 12, 13, 32]] = True
_SKIP = {b"vt", b"vp", b"g", b"o", b"s", b"mtllib", b"usemtl", b"l", b"p", b"cstype", b"deg", b"curv",
         b"surf", b"parm", b"end", b"bmat", b"step", b"shading", b"lod", b"maplib", b"usemap"}


def numbers(block: bytes, dtype=np.float64) -> np.ndarray | None:
    """Every whitespace-separated number of block (float64, or int64), or None when something
    else is there. The core's std::from_chars (correctly rounded, as numpy's text conversion, which
    took most of the text readers' time)."""
    from .. import _core

    return _core.parse_numbers(block if type(block) is bytes else bytes(block), integers=dtype is np.int64)


def _lines(buf: np.ndarray):
    """(start, end) of every line, end excluding the newline."""
    nl = np.flatnonzero(buf == 10)
    starts = np.r_[0, nl + 1]
    ends = np.r_[nl, len(buf)]
    if len(buf) and buf[-1] == 10:
        starts, ends = starts[:-1], ends[:-1]
    return starts, ends


def _select(data: bytes, buf, starts, ends, mask):
    """The bytes of the selected lines (their keyword blanked), one per line, and their offsets."""
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return b"", idx
    s, e = starts[idx], ends[idx]
    if idx[-1] - idx[0] + 1 == idx.size:  # one run of lines: a slice, no copy per line
        block = data[s[0]:e[-1]]
    else:  # every byte of a selected line, its newline included
        lengths = np.r_[starts[1:], len(buf)] - starts
        block = buf[np.repeat(mask, lengths)].tobytes()
    return block, idx


def _per_line(b: np.ndarray, where: np.ndarray) -> np.ndarray:
    """How many of the byte positions ``where`` fall on each line of ``b``."""
    ends = np.flatnonzero(b == 10)
    if len(b) and b[-1] != 10:
        ends = np.r_[ends, len(b)]
    return np.diff(np.r_[0, np.searchsorted(where, ends)])


def _tokens_per_line(block: bytes) -> np.ndarray:
    b = np.frombuffer(block, np.uint8)
    ws = _WS[b]
    return _per_line(b, np.flatnonzero(~ws[1:] & ws[:-1]) + 1 if ws[0] else
                     np.r_[0, np.flatnonzero(~ws[1:] & ws[:-1]) + 1])


def read_obj(data: bytes, shown) -> Mesh:
    buf = np.frombuffer(data, np.uint8)
    if b"\0" in data[:4096]:
        raise MeshIOError(shown, "not an OBJ file (binary data)")
    starts, ends = _lines(buf)
    n = len(starts)
    first = buf[np.minimum(starts, len(buf) - 1)]
    second = np.where(starts + 1 < ends, buf[np.minimum(starts + 1, len(buf) - 1)], 32)
    third = np.where(starts + 2 < ends, buf[np.minimum(starts + 2, len(buf) - 1)], 32)
    sep2, sep3 = _WS[second], _WS[third]
    is_v = (first == ord("v")) & sep2
    is_vn = (first == ord("v")) & (second == ord("n")) & sep3
    is_f = (first == ord("f")) & sep2
    blank = (starts >= ends) | (first == ord("#")) | _WS[first]
    other = ~(is_v | is_vn | is_f | blank)
    if other.any():  # anything else must be a known keyword
        for i in np.flatnonzero(other)[:10000]:
            key = data[starts[i]:ends[i]].split(None, 1)[0] if ends[i] > starts[i] else b""
            if key not in _SKIP:
                raise MeshIOError(shown, f"corrupt OBJ line {i + 1}: unknown keyword "
                                         f"{key[:30].decode('latin-1')!r} (not an OBJ file?)")
    if not is_v.any():
        raise MeshIOError(shown, "OBJ has no vertices ('v x y z' lines)")
    V, colors = _vertices(data, buf, starts, ends, is_v, shown)
    nv = len(V)
    normals = None
    F = None
    if is_f.any():
        F, lines_of_faces, normal_idx = _faces(data, buf, starts, ends, is_f, np.cumsum(is_v), shown)
        if is_vn.any() and normal_idx is not None:
            normals = _vertex_normals(data, buf, starts, ends, is_vn, F, normal_idx, nv, shown)
    precision = "double"
    return Mesh(V, F, normals, {}, str(shown), colors, None, {}, precision)


def _vertices(data, buf, starts, ends, is_v, shown):
    block, idx = _select(data, buf, starts, ends, is_v)
    counts = _tokens_per_line(block)  # the "v" keyword is one token
    width = int(counts[0]) if counts.size else 0
    if not np.all(counts == width) or width not in (4, 5, 7, 8):
        bad = int(np.flatnonzero(counts != width)[0]) if not np.all(counts == width) else 0
        raise MeshIOError(shown, f"corrupt OBJ line {idx[bad] + 1}: a vertex needs 'v x y z' (optionally "
                                 f"w, or r g b), got {int(counts[bad]) - 1} values"
                                 + ("" if np.all(counts == width) else " where the first vertex has "
                                    f"{width - 1}"))
    vals = numbers(block.replace(b"v", b" "))
    if vals is None or vals.size != len(idx) * (width - 1):
        _find_bad(data, starts, ends, idx, shown, float)
    vals = vals.reshape(len(idx), width - 1)
    V = vals[:, :3].copy()
    check_finite(V, shown, line_of=lambda i: int(idx[i]) + 1)
    colors = None
    if width >= 7:
        c = vals[:, 3:6]
        if not np.isfinite(c).all():
            _find_bad(data, starts, ends, idx, shown, float)
        scale = 255.0 if c.max(initial=0) <= 1.0 else 1.0
        colors = np.column_stack([np.clip(np.round(c * scale), 0, 255).astype(np.uint8),
                                  np.full(len(c), 255, np.uint8)])
    return V, colors


def _find_bad(data, starts, ends, idx, shown, conv):
    for i in idx:
        for tok in data[starts[i]:ends[i]].split()[1:]:
            try:
                for part in tok.split(b"/") if conv is int else [tok]:
                    if part or conv is not int:
                        conv(part)
            except ValueError:
                raise MeshIOError(shown, f"corrupt OBJ line {i + 1}: {tok[:30].decode('latin-1')!r} is not "
                                         f"{'an index' if conv is int else 'a number'}") from None
    raise MeshIOError(shown, "corrupt OBJ: cannot parse its numbers")


def _faces(data, buf, starts, ends, is_f, v_before, shown):
    block, idx = _select(data, buf, starts, ends, is_f)
    corners = _tokens_per_line(block) - 1
    raw = np.frombuffer(block, np.uint8)
    slashes = _per_line(raw, np.flatnonzero(raw == 47)) if b"/" in block else np.zeros(len(idx), np.int64)
    double = b"//" in block
    if double:
        block = block.replace(b"//", b"/0/")
    per = np.where(corners > 0, slashes // np.maximum(corners, 1), 0)
    if np.any(corners < 3):
        i = int(np.flatnonzero(corners < 3)[0])
        raise MeshIOError(shown, f"corrupt OBJ line {idx[i] + 1}: a face needs at least 3 corners, "
                                 f"got {int(corners[i])}")
    if np.any(slashes != per * corners) or np.any(per != per[0]) or per[0] > 2:
        i = int(np.flatnonzero((slashes != per * corners) | (per != per[0]))[0]) if np.any(
            (slashes != per * corners) | (per != per[0])) else 0
        raise MeshIOError(shown, f"corrupt OBJ line {idx[i] + 1}: its corners are not all of one form "
                                 f"(v, v/t, v//n or v/t/n) like the other faces'")
    parts = int(per[0]) + 1
    vals = numbers(block.replace(b"f", b" ").replace(b"/", b" "), np.int64)
    total = int(corners.sum()) * parts
    if vals is None or vals.size != total:
        _find_bad(data, starts, ends, idx, shown, int)
    vals = vals.reshape(-1, parts)
    vi = vals[:, 0]
    line_of_corner = np.repeat(np.arange(len(idx)), corners)
    before = v_before[idx][line_of_corner]
    if np.any(vi == 0):
        c = int(np.flatnonzero(vi == 0)[0])
        raise MeshIOError(shown, f"corrupt OBJ line {idx[line_of_corner[c]] + 1}: vertex index 0 "
                                 f"(OBJ counts from 1)")
    vi = np.where(vi < 0, before + vi, vi - 1)
    total_v = int(v_before[-1])
    bad = (vi < 0) | (vi >= total_v)
    if bad.any():
        c = int(np.flatnonzero(bad)[0])
        raise MeshIOError(shown, f"corrupt OBJ line {idx[line_of_corner[c]] + 1}: vertex index "
                                 f"{int(vals[c, 0])} out of range (1..{total_v})")
    ni = None
    if parts == 3 or double:
        ni = vals[:, -1]
    if np.all(corners == 3):
        F, owner = vi.reshape(-1, 3), None
    else:
        lists = np.split(vi, np.cumsum(corners)[:-1])
        F, owner = triangulate(lists, shown)
    face_line = (lambda i: int(idx[owner[i] if owner is not None else i]) + 1)
    check_faces(F, total_v, shown, line_of=face_line)
    if ni is not None:
        if owner is None:
            ni = ni.reshape(-1, 3)
        else:
            nl = np.split(ni, np.cumsum(corners)[:-1])
            ni, _ = triangulate(nl, shown)
    return F, idx, ni


def _vertex_normals(data, buf, starts, ends, is_vn, F, ni, nv, shown):
    """Per-vertex normals when every corner of a vertex names the same normal; else None."""
    block, idx = _select(data, buf, starts, ends, is_vn)
    vals = numbers(block.replace(b"vn", b"  "))
    if vals is None or vals.size != 3 * len(idx):
        raise MeshIOError(shown, f"corrupt OBJ: the {len(idx)} 'vn' lines do not hold 3 numbers each")
    N = vals.reshape(-1, 3)
    nn = len(N)
    ni = np.where(ni < 0, nn + ni, ni - 1)  # relative normal indices: from the end (approximation)
    if np.any((ni < 0) | (ni >= nn)):
        raise MeshIOError(shown, f"corrupt OBJ: a face names normal {int(ni.max()) + 1} of {nn}")
    per_vertex = np.full(nv, -1, np.int64)
    per_vertex[F.ravel()] = ni.ravel()
    if not np.array_equal(per_vertex[F.ravel()], ni.ravel()) or np.any(per_vertex < 0):
        return None  # corners of one vertex with different normals, or unused vertices
    return N[per_vertex]
