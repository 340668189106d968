"""What the benchmarks share: the repository's and the data's folders, the data set's own loader,
and running on a snapshot of the source tree.

The benchmarks are scripts in this folder, run as ``python scripts/bench/bench_x.py`` (not with
``-P``, which would leave the folder off the module path): Python puts the script's folder first
on the module path, so they import this module and each other by name, and nothing else.
"""
from __future__ import annotations

import importlib.util
import os
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DATA = REPO.parent / "shared" / "data"


def data_loader(data_dir=None):
    """The data folder's own loader module (``<data>/load.py``: ``load(path) -> (V, F)``)."""
    folder = Path(data_dir) if data_dir else DATA
    spec = importlib.util.spec_from_file_location("load", folder / "load.py")
    if spec is None or not (folder / "load.py").exists():
        raise FileNotFoundError(f"no data loader at {folder / 'load.py'} (the ../shared/data folder beside the clone)")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def load(name: str, data_dir=None):
    """(V, F) of the data set `name` (F None for a cloud)."""
    folder = Path(data_dir) if data_dir else DATA
    return data_loader(folder).load(str(folder / f"{name}.ply.gz"))


def timed_best(fn, repeat):
    """(seconds, result) of the fastest of `repeat` calls of fn()."""
    best, out = None, None
    for _ in range(repeat):
        t = time.perf_counter()
        r = fn()
        dt = time.perf_counter() - t
        if best is None or dt < best:
            best, out = dt, r
    return best, out


def snapshot(prefix: str) -> Path:
    """Copies meshfilters/ of this tree (built in place; else the installed package, which `pip
    install .` built from it) to a temporary folder and imports it from there, in this process and
    in the child processes it starts (PYTHONPATH): a benchmark then measures the build as it was
    when it started, while the tree is edited. The folder goes at exit."""
    import atexit
    import shutil
    import sys
    import tempfile

    import importlib.util

    source = REPO / "meshfilters"
    if not any(source.glob("_core*.so")):  # built by `pip install .`: the installed copy is the build
        spec = importlib.util.find_spec("meshfilters")
        if spec is None or not spec.origin:
            raise SystemExit("meshfilters is neither built in the tree nor installed: pip install . first")
        source = Path(spec.origin).parent
    snap = Path(tempfile.mkdtemp(prefix=prefix))
    shutil.copytree(source, snap / "meshfilters", ignore=shutil.ignore_patterns("__pycache__"))
    atexit.register(shutil.rmtree, snap, True)
    sys.path.insert(0, str(snap))  # the point of a snapshot: this copy, not the installed package
    os.environ["PYTHONPATH"] = os.pathsep.join(x for x in (str(snap), os.environ.get("PYTHONPATH")) if x)
    return snap
