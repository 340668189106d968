"""meshfilters inside pymeshlab: the MeshLab plugin, or the numpy path when it cannot load.

    import pymeshlab
    from meshfilters import pymeshlab_plugin
    pymeshlab_plugin.load()                       # -> "plugin" or "numpy"
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh("bunny.ply")
    info = ms.generate_cut_pursuit_sparsification(alpha=1.0)

pymeshlab binds a ``MeshSet`` method per filter once, at import; a plugin loaded later is in
``filter_list()`` but is not a method, so :func:`load` binds the methods itself. When the plugin
cannot be loaded (no SDK at build time, another pymeshlab version), it binds methods that run
the same core through numpy with the same parameters, layers and result dict.
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from . import _params

PLUGIN_NAME = "libfilter_meshfilters.so"
_state = {"mode": None, "error": None}


def plugin_path() -> Path | None:
    """The double-precision plugin installed with the package (or $MESHFILTERS_PLUGIN)."""
    env = os.environ.get("MESHFILTERS_PLUGIN")
    if env:
        return Path(env)
    p = Path(__file__).with_name("plugins") / PLUGIN_NAME
    return p if p.exists() else None


def load(*, fallback: bool = True, force_numpy: bool = False) -> str:
    """Makes every meshfilters filter a ``pymeshlab.MeshSet`` method; returns "plugin" or "numpy".

    "plugin": the MeshLab plugin is loaded and its filters are bound (any filter it lacks gets
    the numpy path). "numpy": the plugin could not be loaded (see :func:`load_error`) and the
    numpy path is bound instead; fallback=False raises ImportError then. Safe to call again.
    """
    import pymeshlab

    if _state["mode"] == "plugin" and not force_numpy:
        return "plugin"
    names = list(_params.filters())
    in_plugin = set()
    if not force_numpy:
        path = plugin_path()
        try:
            if path is None:
                raise FileNotFoundError("the MeshLab plugin was not built with this package "
                                        "(the MeshLab SDK was not found at build time)")
            if not any(n in pymeshlab.filter_list() for n in names):
                pymeshlab.load_plugin(str(path))
            in_plugin = {n for n in names if n in pymeshlab.filter_list()}
            if not in_plugin:
                raise RuntimeError(f"the plugin at {path} provides none of the meshfilters filters")
            _state["error"] = None
        except Exception as e:  # pymeshlab raises its own exception type for a bad plugin
            _state["error"] = f"{type(e).__name__}: {e}"
            if not fallback:
                raise ImportError(f"cannot load the meshfilters MeshLab plugin: {_state['error']}") from e
    for n in names:
        if n in in_plugin:
            setattr(pymeshlab.MeshSet, n, _healing(pymeshlab.bind_function(n)))
        elif n in _FALLBACKS:
            setattr(pymeshlab.MeshSet, n, _FALLBACKS[n])
    _state["mode"] = "plugin" if in_plugin else "numpy"
    return _state["mode"]


def _healing(bound):
    """The plugin's filter, plus a workaround for pymeshlab 2025.7: after a plugin filter raised,
    pymeshlab keeps a pointer to that MeshSet's log, and once the MeshSet is freed the next
    logging call (e.g. save_current_mesh) crashes the process. Any successful filter call resets
    it, so a failed call is followed by a tiny one before the error is re-raised."""
    import functools

    @functools.wraps(bound)
    def call(ms, *args, **kwargs):
        try:
            return bound(ms, *args, **kwargs)
        except Exception:
            _reset_pymeshlab_log()
            raise

    return call


def _reset_pymeshlab_log() -> None:
    import numpy as np
    import pymeshlab

    t = pymeshlab.MeshSet()
    t.add_mesh(pymeshlab.Mesh(np.eye(3), np.array([[0, 1, 2]], dtype=np.int32)))
    t.apply_coord_taubin_smoothing(stepsmoothnum=1)


def mode() -> str | None:
    """"plugin", "numpy", or None before load()."""
    return _state["mode"]


def load_error() -> str | None:
    """Why the plugin could not be loaded (None if it was, or if load() was not called)."""
    return _state["error"]


# ---- the numpy path: same parameters, layers and result dicts as the plugin ----------------

def _plain(value):
    """pymeshlab's PercentageValue / PureValue / AbsoluteValue as a number."""
    for attr in ("value",):
        if hasattr(value, attr):
            v = getattr(value, attr)
            return v() if callable(v) else v
    return value


def _fallback_error(name: str, e: Exception):
    import pymeshlab

    return pymeshlab.PyMeshLabException(f"{name}: {e}")


def _layer_label(ms, mesh, what: str) -> str:
    """The plugin's naming: "<input label without extension> (<what>)", then " 2", " 3"..."""
    base = Path(mesh.label()).stem or mesh.label() or "mesh"
    taken = {ms.mesh(i).label() for i in range(ms.mesh_number()) if ms.mesh_id_exists(i)}
    label, i = f"{base} ({what})", 2
    while label in taken:
        label, i = f"{base} ({what}) {i}", i + 1
    return label


def _palette_expression(channel: int, label: str) -> str:
    """A muparser expression giving channel `channel` of label_colors() from the per-vertex
    attribute `label` (MeshLab's per-vertex colour function reads custom attributes by name)."""
    from .sparsify import label_palette

    pal = label_palette()
    n = len(pal)
    # label mod n without a modulo operator: for an integer l >= 0, floor(l / n) is
    # rint((l - (n - 1) / 2) / n), as the offset stays within (-1/2, 1/2).
    index = f"({label}-{n}*rint(({label}-{(n - 1) / 2})/{n}))"
    return "+".join(f"{int(pal[i, channel])}*({index}=={i})" for i in range(n) if pal[i, channel]) or "0"


def _cut_pursuit(self, **kwargs):
    import pymeshlab

    from .sparsify import sparsify

    name = "generate_cut_pursuit_sparsification"
    m = self.current_mesh()
    V = m.vertex_matrix()
    params = {k: _plain(v) for k, v in kwargs.items()}
    faces = m.face_matrix() if m.face_number() > 0 else None
    try:
        r = sparsify(V, faces=faces, **params)
    except ValueError as e:
        raise _fallback_error(name, e) from None
    labels = r.labels.astype(np.float64)
    m.add_vertex_custom_scalar_attribute(labels, "cut_pursuit_label")
    if params.get("color_by_component", False):
        # pymeshlab cannot set the colours of a mesh in place; MeshLab's colour function can,
        # from the label attribute just added, with the palette as an expression.
        self.compute_color_by_function_per_vertex(**{c: _palette_expression(i, "cut_pursuit_label")
                                                     for i, c in enumerate("xyz")}, a="255")
    out = pymeshlab.Mesh(vertex_matrix=r.points)
    out.add_vertex_custom_scalar_attribute(r.representatives.astype(np.float64), "source_index")
    self.add_mesh(out, _layer_label(self, m, "cut pursuit"), set_as_current=True)
    out = {"points": int(len(V)), "components": int(len(r.points)), "iterations": int(r.iterations),
           "energy": float(r.energy[-1]), "seconds": float(r.seconds_graph + r.seconds_solve),
           "alpha": float(r.alpha), "beta": float(r.beta), "solves": int(r.solves),
           "target_reached": bool(r.target_reached)}
    if r.message:
        out["message"] = r.message  # as the MeshLab filter's result (run_sparsify.cpp)
    return out


def _octree(self, **kwargs):
    import pymeshlab

    from .sparsify import octree

    name = "generate_octree_sparsification"
    m = self.current_mesh()
    try:
        r = octree(m.vertex_matrix(), **{k: _plain(v) for k, v in kwargs.items()})
    except ValueError as e:
        raise _fallback_error(name, e) from None
    m.add_vertex_custom_scalar_attribute(r.labels.astype(np.float64), "octree_label")
    out = pymeshlab.Mesh(vertex_matrix=r.points)
    self.add_mesh(out, _layer_label(self, m, "octree"), set_as_current=True)
    return {"points": int(len(m.vertex_matrix())), "components": int(len(r.points)),
            "iterations": int(r.iterations), "seconds": float(r.seconds_graph + r.seconds_solve)}


_FALLBACKS = {"generate_cut_pursuit_sparsification": _cut_pursuit, "generate_octree_sparsification": _octree}
