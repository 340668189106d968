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
        else:
            setattr(pymeshlab.MeshSet, n, _fallback(_params.spec(n)))
    _state["mode"] = "plugin" if in_plugin else "numpy"
    return _state["mode"]


def _healing(bound):
    """The plugin's filter, with its keyword values checked against the declared parameter types
    first (pymeshlab's own conversion fails with "Unable to cast Python instance of type ...",
    which names neither the parameter nor the expected type), plus a workaround for pymeshlab
    2025.7: after a plugin filter raised, pymeshlab keeps a pointer to that MeshSet's log, and
    once the MeshSet is freed the next logging call (e.g. save_current_mesh) crashes the
    process. Any successful filter call resets it, so a failed call is followed by a tiny one
    before the error is re-raised."""
    import functools

    name = bound.__name__

    @functools.wraps(bound)
    def call(ms, *args, **kwargs):
        kwargs = _automatic_as_text(name, checked_values(name, kwargs))
        try:
            return bound(ms, *args, **kwargs)
        except Exception:
            _reset_pymeshlab_log()
            raise

    return call


_EXPECTED = {"bool": "a bool", "int": "an integer", "mesh": "an integer (a layer id)",
             "enum": "a choice name (str) or its index (int)", "float": "a number (int or float)",
             "length": "a number, or pymeshlab.PercentageValue / PureValue"}


def _automatic_as_text(name: str, values: dict) -> dict:
    """The plugin shows an automatic parameter as text ("auto" or a number): None leaves it to the
    filter, a number is passed as its text."""
    spec = _params.spec(name)
    out = {}
    for key, value in values.items():
        try:
            p = spec.param(key)
        except KeyError:
            out[key] = value
            continue
        if not p.automatic:
            out[key] = value
        elif value is not None:
            out[key] = value if isinstance(value, str) else repr(float(value))
    return out


def checked_values(name: str, values: dict) -> dict:
    """The keyword values of filter `name` as pymeshlab can take them, or TypeError / ValueError
    naming the parameter, the type given and the type expected (declared in _params).

    Integral floats for integer parameters become ints (as through the numpy API); unknown
    names and declared ranges are left to the filter, whose messages name them."""
    spec = _params.spec(name)
    out = dict(values)
    for key, value in values.items():
        try:
            p = spec.param(key)
        except KeyError:
            continue
        if p.automatic and (value is None or (isinstance(value, str) and value.strip().lower() in ("", "auto"))):
            continue  # automatic: the filter chooses
        want = _EXPECTED.get(p.type, p.python_type)
        if p.automatic:
            want = "auto or a number (None or 'auto': chosen from the input)"
        integer = p.type in ("int", "mesh", "enum")
        if integer and isinstance(value, (float, np.floating)) and not isinstance(value, (bool, np.bool_)):
            if not (np.isfinite(value) and float(value).is_integer()):
                raise ValueError(f"{name}: parameter {key!r} must be {want}, got {value!r}")
            value = out[key] = int(value)
        if not _acceptable(p.type, value):
            raise TypeError(f"{name}: parameter {key!r} must be {want}, got {type(value).__name__} {value!r:.60}")
        if integer and not isinstance(value, str) and not -2**31 <= int(value) < 2**31:
            raise ValueError(f"{name}: parameter {key!r} must be {want} within [{p.min:g}, {p.max:g}], got {value}")
    return out


def _acceptable(kind: str, value) -> bool:
    if kind == "bool":
        return isinstance(value, (bool, np.bool_, int, np.integer))
    if isinstance(value, (bool, np.bool_)):
        return False  # a bool for a number is a mistake (the numpy API refuses it too)
    if kind in ("int", "mesh"):
        return isinstance(value, (int, np.integer))
    if kind == "enum":
        return isinstance(value, (int, np.integer, str))
    if kind == "length" and type(value).__module__.startswith("pymeshlab"):
        return True  # PercentageValue, PureValue, AbsoluteValue
    if kind in ("float", "length"):
        return isinstance(value, (int, float, np.integer, np.floating))
    return True  # a type declared later: pymeshlab's own conversion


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
# One method per filter, read from the registry: the core runs through numpy, and the declared
# outputs are put into the document as the plugin puts them (document_change.cpp). pymeshlab
# cannot set coordinates, normals or colours of a mesh in place, but MeshLab's per-vertex / per-face
# function filters can, from custom scalar attributes: the numpy path therefore adds the values as
# attributes named meshfilters_* (pymeshlab cannot remove attributes; they stay on the layer).

def _plain(value, diagonal: float = 1.0):
    """pymeshlab's PercentageValue (of the bounding-box diagonal) / PureValue / AbsoluteValue as a number."""
    kind = type(value).__name__
    if hasattr(value, "value"):
        v = value.value
        v = v() if callable(v) else v
        return v * diagonal / 100.0 if kind == "PercentageValue" else v
    return value


def _fallback_error(name: str, e: Exception):
    import pymeshlab

    text = str(e)
    return pymeshlab.PyMeshLabException(text if text.startswith(name + ":") else f"{name}: {text}")


def _layer_label(ms, mesh, what: str) -> str:
    """The plugin's naming: "<input label without extension> (<what>)", then " 2", " 3"..."""
    base = Path(mesh.label()).stem or mesh.label() or "mesh"
    taken = {ms.mesh(i).label() for i in range(ms.mesh_number()) if ms.mesh_id_exists(i)}
    label, i = f"{base} ({what})", 2
    while label in taken:
        label, i = f"{base} ({what}) {i}", i + 1
    return label


def _has_attribute(mesh, name: str, per: str) -> bool:
    try:
        getattr(mesh, f"{per}_custom_scalar_attribute_array")(name)
        return True
    except Exception:  # pymeshlab raises its own type for a missing attribute
        return False


def _scratch(mesh, values, per: str = "vertex") -> str:
    """Adds `values` (one per vertex or face) as a new custom scalar attribute; returns its name."""
    base, i = "meshfilters_value", 1
    name = base
    while _has_attribute(mesh, name, per):
        i += 1
        name = f"{base}_{i}"
    getattr(mesh, f"add_{per}_custom_scalar_attribute")(np.ascontiguousarray(values, dtype=np.float64), name)
    return name


def _set_vertex_scalar(ms, mesh, name: str, values) -> None:
    """The per-vertex attribute `name` = values (replaced if present, as the plugin does)."""
    if not _has_attribute(mesh, name, "vertex"):
        mesh.add_vertex_custom_scalar_attribute(np.ascontiguousarray(values, dtype=np.float64), name)
    else:
        ms.compute_new_custom_scalar_attribute_per_vertex(name=name, expr=_scratch(mesh, values))


def _carried(m, points, r: dict, f) -> tuple[dict, dict]:
    """The new layer's normals, colours and quality (keywords of pymeshlab.Mesh) and custom
    per-vertex scalars (name -> values) from its source points or parts, as the plugin's document
    change (core part_attributes; nearest when every point is at its source). Read before the input
    layer's own changes (its quality then holds the labels). pymeshlab cannot list a mesh's custom
    attributes: of those, the fallback carries the ones meshfilters' filters write (the plugin all)."""
    from . import _core

    sources = [a for a in f.outputs_in("layer_attribute") if a.sources]
    labels = [a for a in f.outputs_in("vertex_attribute") if a.quality]
    if not sources or not labels:
        return {}, {}
    src = np.ascontiguousarray(r[sources[0].name], dtype=np.int32)
    lab = np.ascontiguousarray(r[labels[0].name], dtype=np.int32)
    V = m.vertex_matrix()
    nearest = bool(np.array_equal(points, V[src]))

    def carry(values, kind):
        return _core.part_attributes(np.ascontiguousarray(values, dtype=np.float64), kind, lab, src, nearest)

    out = {"v_normals_matrix": carry(m.vertex_normal_matrix(), "direction")}
    if m.has_vertex_color():  # pymeshlab: RGBA in [0, 1]; MeshLab stores 8 bits
        out["v_color_matrix"] = carry(np.round(m.vertex_color_matrix() * 255), "color") / 255
    if m.has_vertex_scalar():
        out["v_scalar_array"] = carry(m.vertex_scalar_array()[:, None], "scalar")[:, 0]
    own = {a.attribute for a in f.outputs_in("layer_attribute")}
    known = {o.attribute for g in _params.filters().values() for o in g.outputs_in("vertex_attribute", "layer_attribute")}
    scalars = {n: carry(m.vertex_custom_scalar_attribute_array(n)[:, None], "scalar")[:, 0]
               for n in sorted(known - own) if _has_attribute(m, n, "vertex")}
    return out, scalars


def _apply(ms, f, r: dict) -> None:
    """Puts the declared outputs of filter `f` in `r` into the document (current layer = input)."""
    import pymeshlab

    m = ms.current_mesh()
    layers = {o.name: np.ascontiguousarray(r[o.name], dtype=np.float64) for o in f.outputs_in("layer")}
    carried = {k: _carried(m, points, r, f) for k, points in layers.items()}  # before the input changes
    for o in f.outputs:
        if o.name not in r:
            continue
        x = r[o.name]
        if o.role == "vertices":
            ms.compute_coord_by_function(**{c: _scratch(m, x[:, i]) for i, c in enumerate("xyz")})
        elif o.role == "face_normals":
            ms.compute_normal_by_function_per_face(**{c: _scratch(m, x[:, i], "face") for i, c in enumerate("xyz")})
        elif o.role == "vertex_attribute":
            _set_vertex_scalar(ms, m, o.attribute, x)
            if o.quality:
                ms.compute_scalar_by_function_per_vertex(q=o.attribute)
        elif o.role == "vertex_colors":
            ms.compute_color_by_function_per_vertex(**{c: _scratch(m, x[:, i]) for i, c in enumerate("xyz")}, a="255")
    for o in f.outputs_in("layer"):
        keywords, scalars = carried[o.name]
        layer = pymeshlab.Mesh(vertex_matrix=layers[o.name], **keywords)
        for n, x in scalars.items():
            layer.add_vertex_custom_scalar_attribute(np.ascontiguousarray(x, dtype=np.float64), n)
        for a in f.outputs_in("layer_attribute"):
            layer.add_vertex_custom_scalar_attribute(np.asarray(r[a.name], dtype=np.float64), a.attribute)
        ms.add_mesh(layer, _layer_label(ms, m, f.layer_label), set_as_current=True)


def fallback(name: str):
    """The numpy path's MeshSet method of filter `name` (what load() binds without the plugin):
    ``fallback("generate_octree_sparsification")(ms, levels=3)``."""
    return _fallback(_params.spec(name))


def _fallback(f):
    """The MeshSet method of filter `f` through numpy: same parameters, document change and result
    dict as the plugin."""
    def call(ms, **kwargs):
        from . import _core

        kwargs = checked_values(f.name, kwargs)
        m = ms.current_mesh()
        if f.needs_faces and m.face_number() == 0:
            raise _fallback_error(f.name, ValueError("the current mesh has no faces; this filter needs a triangle mesh"))
        diagonal = m.bounding_box().diagonal()
        values, meshes = {}, {}
        for p in f.params:  # a layer parameter not given is the current layer, as in MeshLab
            if p.type == "mesh":
                values[p.name] = kwargs.pop(p.name, kwargs.pop(p.python_name, ms.current_mesh_id()))
        for key, value in kwargs.items():
            try:
                p = f.param(key)
            except KeyError:
                values[key] = value  # the core names the unknown parameter
                continue
            if p.automatic and isinstance(value, str):
                value = None if value.strip().lower() in ("", "auto") else float(value)
            values[key] = _plain(value, diagonal) if p.type == "length" else value
        try:
            for p in f.params:
                if p.type == "mesh":
                    if not ms.mesh_id_exists(int(values[p.name])):
                        raise ValueError(f"{p.name}: no layer with id {values[p.name]}")
                    other = ms.mesh(int(values[p.name]))
                    meshes[p.name] = (other.vertex_matrix(), np.ascontiguousarray(other.face_matrix(), dtype=np.int32))
            F = np.ascontiguousarray(m.face_matrix(), dtype=np.int32)
            r = _params.run(f.name, m.vertex_matrix(), F, values, meshes, length_scale=diagonal)
        except (ValueError, MemoryError, _core.MeshFilterError, _core.Cancelled) as e:
            raise _fallback_error(f.name, e) from None
        _apply(ms, f, r)
        # pymeshlab keeps only the numbers of a plugin's result dict (texts are dropped), and
        # returns None for an empty one
        return {k: v for k, v in f.summary(r).items() if not isinstance(v, str)} or None

    call.__name__ = f.name
    call.__doc__ = f.description
    return call
