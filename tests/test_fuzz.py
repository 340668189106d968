"""Property-based fuzzing of every declared filter through both front doors (issue 7).

Every filter of meshfilters._params is fuzzed through the numpy API and through pymeshlab with
the plugin (a third of the pymeshlab cases of a filter that has a numpy fallback in
meshfilters.pymeshlab_plugin run that fallback instead): hypothesis draws odd and broken inputs and parameters (fuzz_cases.py), a child
process runs each case (fuzz_child.py) and the oracle (fuzz_oracle.py) judges it: the process
survives, and the call either succeeds with finite output that passes the filter's invariants
(for one numpy case in fuzz_oracle.THREADS_EVERY also the same bits with 1 and 2 threads)
or raises an expected exception whose message names the problem, leaving its input (the arrays,
or the MeshSet's layers, vertices and faces) as it was.

    pytest -m fuzz tests/test_fuzz.py              # this file only (about 2 minutes)
    MF_FUZZ_EXAMPLES=2000 pytest -m fuzz ...        # more cases per filter and door
    python scripts/tools/fuzz.py --cases 10000            # the long mode, docs/fuzzing.md

The runs are reproducible: a fixed seed per filter and door, no example database. Findings
(fuzz_oracle.KNOWN) are counted, not failed, by the fuzz tests; each has a regression case
below marked xfail(strict=True), which starts failing once the finding is fixed (then drop the
mark and the KNOWN entry).
"""
from __future__ import annotations

import os
import zlib

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, seed, settings

from support import fuzz_cases
from support.fuzz_cases import Case, _cube, _grid, _tetra
from support.fuzz_child import Child
from support.fuzz_oracle import KNOWN
from support.helpers import IN_CI, need
from meshfilters import _params

pytestmark = pytest.mark.fuzz

FILTERS = list(_params.filters())
# About 16000 cases in all (2 minutes on this 2-core machine when idle, 4 under a load of 5),
# shared by the filters and doors, so that the budget stays the same when filters are added.
EXAMPLES = int(os.environ.get("MF_FUZZ_EXAMPLES", str(max(300, 16000 // (2 * len(FILTERS))))))
# Seconds a case may take before it is a hang (times fuzz_cases.timeout_factor for the cases
# whose iteration counts are large); a case takes milliseconds.
TIMEOUT = float(os.environ.get("MF_FUZZ_TIMEOUT", "10"))


@pytest.fixture(scope="module")
def child():
    with Child() as c:
        yield c


def _need_plugin(child: Child, case: Case) -> None:
    if case.door == "pymeshlab":
        if child.proc is None:
            child._start()
        if child.plugin != "plugin":
            need(f"the MeshLab plugin in pymeshlab ({child.plugin}; set MESHFILTERS_PLUGIN or build it)")


def run(child: Child, case: Case):
    _need_plugin(child, case)
    return child.run(case, timeout=TIMEOUT * fuzz_cases.timeout_factor(case))


def report(case: Case, verdict) -> str:
    return f"{case.filter} via {case.door}: {case.how}\n{verdict.describe()}\n--- reproducer:\n{case.reproducer()}"


# ------------------------------------------------------------------------------- coverage

def test_every_declared_filter_has_a_fuzz_mapping():
    """A filter declared in the core but unknown to the fuzzer fails here, naming what to add."""
    from support.fuzz_doors import numpy_entry

    for name in FILTERS:
        numpy_entry(name)  # KeyError naming the table to extend
        assert fuzz_cases.family(name) in fuzz_cases.FAMILIES, name
    assert {fuzz_cases.family(n) for n in FILTERS} == set(fuzz_cases.FAMILIES)


def test_every_filter_is_a_meshset_method_with_the_plugin():
    pymeshlab = pytest.importorskip("pymeshlab")
    from meshfilters import pymeshlab_plugin

    if pymeshlab_plugin.plugin_path() is None:
        need("the MeshLab plugin (set MESHFILTERS_PLUGIN or build it)")
    assert pymeshlab_plugin.load(fallback=False) == "plugin"
    for name in FILTERS:
        assert name in pymeshlab.filter_list() and callable(getattr(pymeshlab.MeshSet, name)), name


def test_the_child_attributes_crashes_and_hangs_to_their_case(child):
    """A case that kills the child is a crash, one that never returns a hang; the next case runs."""
    V, F = _tetra()
    ok = Case("apply_coord_high_order_normal_denoising", "numpy", V, F)
    crash = Case("apply_coord_high_order_normal_denoising", "numpy", V, F, progress="abort")
    hang = Case("apply_coord_high_order_normal_denoising", "numpy", V, F, progress="sleep")
    assert child.run(ok).status == "ok"
    v = child.run(crash)
    assert v.status == "crash" and "SIGABRT" in v.message, v.describe()
    assert child.run(hang, timeout=3).status == "hang"
    assert child.run(ok).status == "ok"  # a new child took over


# ----------------------------------------------------------------------------- the fuzzing

@pytest.mark.parametrize("door", fuzz_cases.DOORS)
@pytest.mark.parametrize("name", FILTERS)
def test_fuzz(child, name, door):
    @seed(zlib.crc32(f"{name} {door}".encode()))
    @settings(max_examples=EXAMPLES, database=None, deadline=None, derandomize=False,
              suppress_health_check=list(HealthCheck), phases=(Phase.explicit, Phase.generate, Phase.shrink),
              print_blob=False)
    @given(fuzz_cases.cases(name, door))
    def prop(case):
        v = run(child, case)
        assert v.passed, report(case, v)

    prop()


def test_the_oracle_compares_one_and_two_threads(monkeypatch):
    """The determinism check passes the real core and catches a result that depends on threads."""
    from support import fuzz_oracle

    case = Case(WHO, "numpy", _V, _F)
    assert fuzz_oracle._check_threads(case) == []
    monkeypatch.setattr(fuzz_oracle, "numpy_call", lambda c: (lambda *a, threads, **k: {"x": float(threads)}, (), {}))
    assert fuzz_oracle._check_threads(case) == ["threads=1 and threads=2 give different results (not bit-identical)"]
    fraction = np.mean([fuzz_oracle.threads_sampled(Case(CP, "numpy", _P + i)) for i in range(800)])
    assert abs(fraction - 1 / fuzz_oracle.THREADS_EVERY) < 0.05, fraction


# ------------------------------------------------------------------------- regression cases

CP, OCT = "generate_cut_pursuit_sparsification", "generate_octree_sparsification"
WHO, NORMALS, LAP = ("apply_coord_high_order_normal_denoising", "apply_normal_high_order_filtering",
                     "apply_coord_laplacian_normal_denoising")
NOISE, ERROR = "apply_coord_gaussian_noise", "compute_denoising_error"
_rng = np.random.default_rng(7)
_P = np.round(_rng.normal(size=(12, 3)), 2)  # short numbers: short reproducers
_V, _F = _grid(3, 3)
_V[:, 2] = np.round(0.05 * _rng.normal(size=len(_V)), 3)


def _clusters(seed, n=103):
    """n points around three centres 10 apart (the fuzzer's "clusters" shape)."""
    rng = np.random.default_rng(seed)
    c = rng.normal(scale=10, size=(3, 3))
    return np.round(c[rng.integers(3, size=n)] + rng.normal(scale=0.1, size=(n, 3)), 2)


def _nan(V):
    V = V.copy()
    V[2, 1] = np.nan
    return V


def _nonmanifold(V, F):
    a, b = F[0, 0], F[0, 1]
    return np.vstack([V, [[0.5, 0.5, 1.0], [0.4, 0.6, -1.0]]]), np.vstack([F, [[b, a, len(V)], [a, b, len(V) + 1]]])


def _flipped(F):
    F = F.copy()
    F[3] = F[3, ::-1]
    return F


def _collapsed(V, F):
    V = V.copy()
    V[F[2, 2]] = 0.5 * (V[F[2, 0]] + V[F[2, 1]])
    return V


def _finding(fid: str):
    known = {k.id: k.title for k in KNOWN}
    return pytest.mark.xfail(strict=True, reason=f"finding {fid}: {known[fid]}")


# (id, case, finding or None). A case passes when its verdict is ok or a clean error; a finding's
# case is expected to fail until it is fixed.
REGRESSIONS = [
    # clouds
    ("l0-update-overflow", Case("apply_coord_l0_denoising", "pymeshlab", _cube()[0] * 1.7e308, _cube()[1].astype(np.int32),
                                params={"folding_free_update": True}), None),
    ("cloud-nan", Case(CP, "numpy", _nan(_P)), None),
    ("cloud-nan-pymeshlab", Case(CP, "pymeshlab", _nan(_P)), None),
    ("cloud-k-above-points", Case(CP, "numpy", _P[:5]), None),
    ("cloud-one-point-octree", Case(OCT, "numpy", _P[:1]), None),
    ("cloud-empty", Case(CP, "numpy", np.zeros((0, 3))), None),
    ("cloud-64-dimensions-octree", Case(OCT, "numpy", _rng.normal(size=(20, 64))), None),
    ("cloud-all-equal", Case(CP, "numpy", np.ones((20, 3))), None),
    ("cloud-as-mesh-tuple", Case(CP, "numpy", _tetra(), notes=("points_ragged",)), None),
    ("cloud-x2^40", Case(CP, "numpy", np.ldexp(_P, 40), scale_pow2=40), None),
    ("cloud-target-not-l0", Case(CP, "numpy", _P, params={"target_points": 5, "regularization": "tv"}), None),
    ("cloud-unknown-parameter", Case(CP, "pymeshlab", _P, params={"bogus": 1.0}), None),
    ("cloud-enum-out-of-range", Case(CP, "pymeshlab", _P, params={"regularization": 7}), None),
    ("mesh-to-cloud-filter", Case(OCT, "pymeshlab", _V, _F), None),
    ("cloud-cancel", Case(CP, "numpy", _P, progress="cancel", notes=("progress_cancel",)), None),
    ("cloud-progress-raises", Case(OCT, "numpy", _P, progress="raise", notes=("progress_raise",)), None),
    # meshes
    ("mesh-cloud-to-denoise", Case(WHO, "numpy", _V, None), None),
    ("mesh-cloud-to-denoise-pymeshlab", Case(WHO, "pymeshlab", _V, None), None),
    ("mesh-nan", Case(LAP, "numpy", _nan(_V), _F), None),
    ("mesh-non-manifold-edge", Case(WHO, "numpy", *_nonmanifold(_V, _F)), None),
    ("mesh-non-manifold-edge-pymeshlab", Case(NORMALS, "pymeshlab", *_nonmanifold(_V, _F)), None),
    ("mesh-inconsistent-orientation", Case(LAP, "pymeshlab", _V, _flipped(_F)), None),
    ("mesh-zero-area", Case(WHO, "numpy", _collapsed(_V, _F), _F), None),
    ("mesh-index-out-of-range", Case(NOISE, "numpy", _V, np.vstack([_F, [[0, 1, 99]]])), None),
    ("mesh-negative-index", Case(WHO, "numpy", _V, np.vstack([_F, [[0, -1, 2]]])), None),
    ("mesh-fractional-index", Case(NORMALS, "numpy", _V, _F + 0.5, notes=("F_not_integer",)), None),
    ("mesh-isolated-vertices-stay", Case(WHO, "numpy", np.vstack([_V, [[9.0, 9, 9]]]), _F), None),
    ("mesh-x2^-40", Case(LAP, "numpy", np.ldexp(_V, -40), _F, scale_pow2=-40), None),
    ("mesh-cancel", Case(WHO, "numpy", _V, _F, progress="cancel", notes=("progress_cancel",)), None),
    ("mesh-no-layer-pymeshlab", Case(NOISE, "pymeshlab", _V, _F, setup="no_mesh"), None),
    ("error-self", Case(ERROR, "numpy", _V, _F, reference=(_V, _F)), None),
    ("error-missing-layer", Case(ERROR, "pymeshlab", _V, _F, reference=(_V, _F), params={"reference_mesh": 99}), None),
    ("error-reference-cloud", Case(ERROR, "pymeshlab", _V, _F, reference=(_V, None), params={"reference_mesh": 0}),
     None),
    # findings of the fuzzer: fixed (None), or still open (the finding's id)
    ("progress-numpy-bool", Case(WHO, "numpy", _V, _F, progress="numpy_bool", notes=("progress_bad_return",)),
     None),
    ("threads-none", Case(OCT, "numpy", _P, threads=None, notes=("threads_bad",)), None),
    ("threads-2^31", Case(WHO, "numpy", _V, _F, threads=2**31, notes=("threads_bad",)), None),
    ("pymeshlab-str-parameter", Case(LAP, "pymeshlab", _V, _F, params={"alpha": "10"}), None),
    ("pymeshlab-float-for-int", Case(CP, "pymeshlab", _P, params={"k": 2.5}), None),
    ("pymeshlab-none-for-bool", Case(WHO, "pymeshlab", _V, _F, params={"dynamic_weights": None}), None),
    ("pymeshlab-int-beyond-c-int", Case(OCT, "pymeshlab", _P, params={"levels": 2**40}), None),
    ("huge-equal-cloud-octree", Case(OCT, "numpy", np.tile([[-2.2e307, 1.1e308, 1.8e307]], (103, 1))), None),
    ("huge-equal-cloud-octree-pymeshlab", Case(OCT, "pymeshlab", np.tile([[-2.2e307, 1.1e308, 1.8e307]], (103, 1))),
     None),
    ("huge-equal-cloud-x2^1020", Case(CP, "numpy", np.ldexp(np.tile([[-0.2, 1.0, 0.15]], (20, 1)), 1020),
                                      scale_pow2=1020), None),
    ("error-reference-1e-300-of-the-mesh", Case(ERROR, "numpy", np.ldexp(_V, 1000), _F, scale_pow2=1000,
                                                reference=(np.array([[100.0, 100, 100], [101, 100, 100], [100, 101, 100]]),
                                                           np.array([[2, 1, 0]]))), None),
    ("target-search-slow", Case(CP, "numpy", _clusters(4), params={"k": 54, "target_points": 30, "reduced": "tv"},
                                threads=1), None),
    ("complex-points", Case(CP, "numpy", _P + 1j, notes=("points_complex",)), None),
    ("cut-pursuit-energy-length", Case(CP, "numpy", np.outer(_rng.normal(size=18), _rng.normal(size=3)),
                                       params={"regularization": "l2", "k": 1}), None),
    ("huge-mesh-zero-area", Case(WHO, "numpy", _V * 1e200, _F), None),
    ("huge-cloud-other-partition", Case(CP, "numpy", np.ldexp(_P, 600), scale_pow2=600), None),
    ("tiny-cloud-hang", Case(CP, "numpy", np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]]) * 1e-160,
                             params={"alpha": 0.0, "k": 1}), None),
    ("tiny-mesh-noise-absolute", Case(NOISE, "numpy", np.ldexp(_V, -1000), _F, scale_pow2=-1000), None),
    ("error-isolated-vertex-sentinel", Case(ERROR, "numpy", np.vstack([_V, [[9.0, 9, 9]]]), _F, reference=(_V, _F)),
     None),
    ("noise-no-edge-length", Case(NOISE, "numpy", np.full((3, 3), 2.0**-40), np.array([[0, 1, 2]]), scale_pow2=-40),
     None),
]


@pytest.mark.parametrize("rid, case", [pytest.param(r, c, id=r, marks=[_finding(f)] if f else [])
                                       for r, c, f in REGRESSIONS])
def test_regression(child, rid, case):
    _need_plugin(child, case)
    v = child.run(case, timeout=5.0)  # a few ms each; the hang finding waits this long
    assert v.status in ("ok", "error"), report(case, v)


def test_every_finding_has_a_regression_case():
    assert {k.id for k in KNOWN} == {f for _, _, f in REGRESSIONS if f}


# ------------------------------------------------------- pymeshlab: input untouched on failure

# Every way the fuzzer found to make a pymeshlab call fail, as (id, make(filter) -> Case or None).
def _first(spec, types):
    return next((p for p in spec.params if p.type in types), None)


def _path_param_range(name):
    p = _first(_params.spec(name), ("float", "int"))
    return p and {p.name: (p.max * 2 + 1) if p.type == "float" else int(p.max) + 1}


def _path_param_nan(name):
    p = _first(_params.spec(name), ("float",))
    return p and {p.name: float("nan")}


def _path_param_type(name):
    p = _first(_params.spec(name), ("float", "int", "bool"))
    return p and {p.name: "x"}


def _path_enum(name):
    p = _first(_params.spec(name), ("enum",))
    return p and {p.name: "nope"}


def _input(name):
    """A valid input of the filter: a cloud or a mesh, with a reference layer when it takes one."""
    spec = _params.spec(name)
    if not spec.needs_faces:
        return {"points": _P}
    out = {"points": _V, "faces": _F}
    if _first(spec, ("mesh",)):
        out.update(reference=(_V + 0.01, _F), params={_first(spec, ("mesh",)).name: 0})
    return out


def _with(name, **changes):
    kw = _input(name)
    params = dict(kw.pop("params", {}))
    params.update(changes.pop("params", {}) or {})
    kw.update(changes)
    return Case(name, "pymeshlab", params=params, **kw)


ERROR_PATHS = {
    "no-mesh": lambda n: _with(n, setup="no_mesh"),
    "unknown-parameter": lambda n: _with(n, params={"bogus": 1.0}),
    "parameter-out-of-range": lambda n: _path_param_range(n) and _with(n, params=_path_param_range(n)),
    "parameter-nan": lambda n: _path_param_nan(n) and _with(n, params=_path_param_nan(n)),
    "parameter-wrong-type": lambda n: _path_param_type(n) and _with(n, params=_path_param_type(n)),
    "enum-unknown-name": lambda n: _path_enum(n) and _with(n, params=_path_enum(n)),
    "nan-coordinates": lambda n: _with(n, points=_nan(_input(n)["points"])),
    "cloud-given-to-mesh-filter": lambda n: _params.spec(n).needs_faces and _with(n, faces=None),
    "too-few-points": lambda n: not _params.spec(n).needs_faces and _with(n, points=_P[:3]),
    "non-manifold-edge": lambda n: _params.spec(n).needs_faces and _with(n, **dict(zip(("points", "faces"),
                                                                                         _nonmanifold(_V, _F)))),
    "inconsistent-orientation": lambda n: _params.spec(n).needs_faces and _with(n, faces=_flipped(_F)),
    "zero-area-face": lambda n: _params.spec(n).needs_faces and _with(n, points=_collapsed(_V, _F)),
    "reference-layer-missing": lambda n: _first(_params.spec(n), ("mesh",)) and _with(
        n, params={_first(_params.spec(n), ("mesh",)).name: 99}),
    "reference-layer-without-faces": lambda n: _first(_params.spec(n), ("mesh",)) and _with(n, reference=(_V, None)),
}
# Paths every filter that can take them must refuse (the others may accept the input, e.g. the
# noise and the error metrics do not need a manifold mesh).
MUST_FAIL = {"no-mesh", "unknown-parameter", "parameter-out-of-range", "parameter-nan", "parameter-wrong-type",
             "enum-unknown-name", "cloud-given-to-mesh-filter", "reference-layer-missing",
             "reference-layer-without-faces"}


@pytest.mark.parametrize("name, path", [(n, p) for n in FILTERS for p, make in ERROR_PATHS.items() if make(n)])
def test_pymeshlab_input_untouched_on_failure(child, name, path):
    """When a filter raises, the MeshSet has the same layers, current mesh, vertices, faces, normals
    and vertex quality as before (fuzz_doors.same_meshset, checked by the oracle)."""
    case = ERROR_PATHS[path](name)
    v = run(child, case)
    changed = [p for p in v.problems if "changed the MeshSet" in p]
    assert not changed, report(case, v)
    assert v.status not in ("crash", "hang", "skipped"), report(case, v)
    if path in MUST_FAIL:
        assert v.status in ("error", "known") and v.exc, report(case, v)
