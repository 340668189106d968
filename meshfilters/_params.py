"""The filter registry of the C++ core, as seen from Python.

Every front door (numpy API, pymeshlab shim, CLI, docs, type stubs) reads the filters, their
parameters (names, types, defaults, ranges, help) and their outputs (result keys, types, where
they go) from here; nothing in Python repeats them (plugin_cpp/core/registry_*.cpp declare them).
"""
from __future__ import annotations

import dataclasses
import keyword
from dataclasses import dataclass
from functools import lru_cache
from typing import Callable, Optional, Union

import numpy as np

from . import _core

#: The progress argument of every filter function: True for a bar, a callable
#: f(percent, stage) -> bool | None (False cancels), or None / False for nothing.
Progress = Union[bool, Callable[[int, str], Optional[bool]], None]


@dataclass(frozen=True)
class Param:
    name: str
    display: str
    type: str  # bool | int | float | length | enum | mesh (a layer id)
    default: float
    min: float
    max: float
    choices: tuple
    help: str
    automatic: bool = False  # default chosen from the input at run time (Python: None)

    @property
    def python_name(self) -> str:
        """The Python keyword: the name, with a trailing _ when it is a Python keyword (lambda_)."""
        return self.name + "_" if keyword.iskeyword(self.name) else self.name

    @property
    def fixed_default(self):
        """The declared default as a Python value (for an automatic parameter: used when named)."""
        if self.type == "bool":
            return bool(self.default)
        if self.type in ("int", "mesh"):
            return int(self.default)
        if self.type == "enum":
            return self.choices[int(self.default)]
        return float(self.default)

    @property
    def python_default(self):
        """The Python keyword's default: None (automatic) or the fixed default."""
        return None if self.automatic else self.fixed_default

    @property
    def python_type(self) -> str:
        t = {"bool": "bool", "int": "int", "enum": "str", "mesh": "int"}.get(self.type, "float")
        return f"Optional[{t}]" if self.automatic else t

    @property
    def range_text(self) -> str:
        if self.type == "enum":
            return f"one of {', '.join(self.choices)}"
        rng = f"in [{self.min:g}, {self.max:g}]"
        return rng + ("; None: automatic" if self.automatic else "")


_OUTPUT_TYPES = {"int": "int", "float": "float", "bool": "bool", "str": "str", "float_array": "np.ndarray",
                 "int_array": "np.ndarray", "matrix": "np.ndarray", "colors": "np.ndarray"}


@dataclass(frozen=True)
class Output:
    name: str
    type: str  # int | float | bool | str | float_array | int_array | matrix | colors
    role: str  # value | vertices | face_normals | layer | vertex_attribute | layer_attribute | vertex_colors
    help: str
    attribute: str = ""  # vertex_attribute / layer_attribute: the attribute's name in MeshLab
    quality: bool = False  # vertex_attribute: also the vertex quality
    optional: bool = False
    sources: bool = False  # layer_attribute: the input point each new point stands for

    @property
    def python_type(self) -> str:
        return _OUTPUT_TYPES[self.type]

    @property
    def scalar(self) -> bool:
        return self.type in ("int", "float", "bool", "str")


@dataclass(frozen=True)
class Filter:
    name: str
    display: str
    category: str
    kind: str
    needs_faces: bool
    description: str
    params: tuple
    outputs: tuple = ()
    layer_label: str = ""
    python_function: str = ""
    python_method: str = ""
    python_result: str = ""
    cli_command: str = ""

    def param(self, name: str) -> Param:
        """The parameter called `name` (core name or Python keyword)."""
        for p in self.params:
            if name in (p.name, p.python_name):
                return p
        raise KeyError(name)

    def output(self, name: str) -> Output:
        for o in self.outputs:
            if o.name == name:
                return o
        raise KeyError(name)

    def outputs_in(self, *roles: str) -> tuple:
        return tuple(o for o in self.outputs if o.role in roles)

    def summary(self, result) -> dict:
        """The scalar value outputs of `result` (a dict of outputs or a result object): the result
        dict of MeshLab / pymeshlab and the CLI's --json. An empty text is left out (pymeshlab
        drops it from the plugin's dict)."""
        get = result.get if isinstance(result, dict) else (lambda k: getattr(result, k, None))
        out = {}
        for o in self.outputs:
            v = get(o.name)
            if o.role == "value" and o.scalar and v is not None and v != "":
                out[o.name] = v
        return out


@lru_cache(maxsize=None)
def filters() -> dict:
    """Filter name -> Filter, in menu order."""
    out = {}
    for f in _core.filter_specs():
        params = tuple(Param(p["name"], p["display"], p["type"], p["default"], p["min"], p["max"],
                             tuple(p["choices"]), p["help"], p["automatic"]) for p in f["params"])
        outputs = tuple(Output(**o) for o in f["outputs"])
        out[f["name"]] = Filter(f["name"], f["display"], f["category"], f["kind"], f["needs_faces"],
                                f["description"], params, outputs, f["layer_label"], f["python_function"],
                                f["python_method"], f["python_result"], f["cli_command"])
    return out


def spec(name: str) -> Filter:
    try:
        return filters()[name]
    except KeyError:
        raise ValueError(f"unknown filter {name!r}; known: {', '.join(filters())}") from None


def for_function(function: str) -> list:
    """The filters the numpy function `function` runs (one per method), in menu order."""
    return [f for f in filters().values() if f.python_function == function]


def for_command(command: str) -> list:
    """The filters the CLI subcommand `command` runs."""
    return [f for f in filters().values() if f.cli_command == command]


def to_core(name: str, values: dict) -> dict:
    """Python keyword values -> the numbers the core expects (enum names to indices, lambda_ to
    lambda); None for an automatic parameter leaves it to the filter.

    Unknown names, wrong types and ranges are checked by the core, which names the parameter.
    """
    f = spec(name)
    out = {}
    for key, value in values.items():
        try:
            p = f.param(key)
        except KeyError:
            out[key] = value  # the core reports unknown names with the list of known ones
            continue
        if value is None and p.automatic:
            continue
        if p.type == "enum" and isinstance(value, str):
            if value not in p.choices:
                raise ValueError(f"{name}: parameter {key!r} must be one of {', '.join(p.choices)}, got {value!r}")
            value = p.choices.index(value)
        elif isinstance(value, bool) and p.type != "bool":
            raise ValueError(f"{name}: parameter {key!r} must be a number, got a bool")
        elif p.type in ("int", "enum") and isinstance(value, float) and not value.is_integer():
            raise ValueError(f"{name}: parameter {key!r} must be an integer, got {value!r}")
        out[p.name] = value
    return out


def run(name: str, V, F, params: dict, meshes: Optional[dict] = None, threads: int = 0, progress=None,
        length_scale: Optional[float] = None) -> dict:
    """Runs filter `name` through the core: V (#V by d float64), F (#F by 3 int32, 0 by 3 for a
    cloud), Python keyword values, {mesh parameter: (V, F)}. Length parameters are absolute; their
    percentage defaults are of `length_scale` (default: the bounding-box diagonal of V). Returns
    every declared output."""
    F = np.zeros((0, 3), dtype=np.int32) if F is None else F
    if length_scale is None:
        has_length = any(p.type == "length" for p in spec(name).params)
        length_scale = float(np.linalg.norm(np.ptp(V, axis=0))) if has_length and len(V) else 1.0
    return dict(_core.run_filter(name, V, F, to_core(name, params), meshes or {}, threads=threads, progress=progress,
                                 length_scale=length_scale))


# ---- result classes, built from the declared outputs --------------------------------------

def result_fields(class_name: str) -> list:
    """(name, type, help, has_default) of the result class `class_name`: the union of the outputs
    of the filters returning it; an output some filter lacks (or optional) defaults to None."""
    members = [f for f in filters().values() if f.python_result == class_name]
    seen: dict = {}
    for f in members:
        for o in f.outputs:
            seen.setdefault(o.name, []).append(o)
    out = []
    for name, os_ in seen.items():
        default = len(os_) < len(members) or any(o.optional for o in os_)
        out.append((name, os_[0].python_type, os_[0].help, default))
    return out


def result_class(class_name: str, module: str, extra=()):
    """A dataclass `class_name` with one field per output (result_fields) plus `extra`
    (name, type, help) fields the Python function adds, documented from the declarations."""
    fields = result_fields(class_name)
    types = {"int": int, "float": float, "bool": bool, "str": str, "np.ndarray": np.ndarray}
    required = [(n, types[t]) for n, t, _, d in fields if not d] + [(n, types[t]) for n, t, _ in extra]
    defaulted = [(n, Optional[types[t]], dataclasses.field(default=None)) for n, t, _, d in fields if d]
    cls = dataclasses.make_dataclass(class_name, required + defaulted)
    cls.__module__ = module
    users = ", ".join(sorted({f.python_function for f in filters().values() if f.python_result == class_name}))
    lines = [f"Result of {users} (fields: the declared outputs of the filters).", ""]
    for n, _, h, d in fields:
        lines.append(f"{n}: {h}" + (" (None when not computed)" if d else ""))
    for n, _, h in extra:
        lines.append(f"{n}: {h}")
    cls.__doc__ = "\n".join(lines)
    cls.__extra_fields__ = tuple(extra)
    return cls


def make_result(cls, result: dict, **extra):
    names = {f.name for f in dataclasses.fields(cls)}
    return cls(**{k: v for k, v in result.items() if k in names}, **extra)


def docstring(name: str, lead: str) -> str:
    """A numpy-style docstring for the function that runs filter `name`."""
    f = spec(name)
    lines = [lead, "", f.description, "", "Parameters", "----------"]
    for p in f.params:
        lines.append(f"{p.python_name} : {p.python_type}, default {p.python_default!r}")
        lines.append(f"    {p.help} ({p.range_text})")
    return "\n".join(lines)
