"""The fuzzer's oracle: did one call (fuzz_doors.run) behave?

A call passes when it
  * succeeded with finite output that satisfies the invariants of its kind of result
    (sparsification: every point labelled, labels in range, parts non-empty, count <= #points,
    representatives are members; denoising: V the same shape and finite, F unchanged, unit
    normals; error metrics finite or the documented -1 sentinel, in their ranges), did not
    modify its input, and - when the input is another case's times 2^k - gives that case's
    output times 2^k (the documented scale invariance), or
  * raised an exception of an expected type (ValueError / RuntimeError through numpy;
    pymeshlab's exception, RuntimeError, or the shim's TypeError / ValueError through pymeshlab)
    whose message names one of the case's facts (fuzz_cases.facts) or a parameter, is not a
    bare C++ what(), and left the input (numpy arrays, or the MeshSet's layers, vertices and
    faces) as it was.
Known findings (KNOWN) are failures already reported to the lead; they are counted, not failed.
"""
from __future__ import annotations

import math
import os
import pickle
import re
import zlib
from dataclasses import dataclass, field

import numpy as np

from .fuzz_cases import Case, facts
from .fuzz_doors import Raw, fingerprint, numpy_call, run, same_meshset

# Messages that say nothing to a user: bare C++ what() strings and binding-layer boilerplate.
UNCLEAR = (
    r"^std::", r"\bbad_cast\b", r"\bbad_alloc\b", r"_M_range_check", r"vector::", r"basic_string::",
    r"\bmap::at\b", r"^\W*$", r"internal error", r"unknown exception",
    r"Unable to cast Python instance", r"incompatible function arguments", r"^\s*'?\w+'?\s*$",
)
# A message naming a parameter says what is wrong with it when it also says what it must be.
_CONSTRAINT = r"must|only|above|below|smaller|larger|at least|at most|outside|not used|unknown|not found|range"


@dataclass
class Verdict:
    status: str                  # ok | error | fail | known | skipped | crash | hang
    kind: str = ""               # error kind of a clean error (fuzz_cases._FACTS kinds, "parameter")
    exc: str = ""
    message: str = ""
    problems: list = field(default_factory=list)
    finding: str = ""            # id of the known finding that explains the problems
    seconds: float = 0.0

    @property
    def passed(self) -> bool:
        return self.status in ("ok", "error", "known", "skipped")

    def describe(self) -> str:
        head = f"{self.status}: {self.exc}: {self.message}" if self.exc else self.status
        return "\n".join([head[:2000]] + [f"  - {p}" for p in self.problems])


# ---------------------------------------------------------------------------- known findings

@dataclass(frozen=True)
class Known:
    id: str
    title: str
    door: str | None         # None: both
    pattern: str             # regex on "<status>: <exception type>: <message> | <problems>"
    needs: tuple = ()        # facts the case must have (fuzz_cases.facts names)
    params: tuple = ()       # parameters the case must set


#: Failures found by the fuzzer and not fixed (tests/test_fuzz.py keeps one reproducer of each as
#: an xfail(strict=True) regression test). None now: the twelve it found are fixed and their
#: reproducers are ordinary regression tests (the last, l0-update-overflow: l0 denoising with the
#: folding-free update on coordinates near 1.7e308 moved a vertex past the largest double; now a
#: clear error saying to scale the mesh down).
KNOWN: list[Known] = []


def _known(case: Case, v: Verdict) -> str:
    text = f"{v.status}: {v.exc}: {v.message} | " + " | ".join(v.problems)
    have = {f.name for f in facts(case)}
    for k in KNOWN:
        if (k.door is None or k.door == case.door) and set(k.needs) <= have and set(k.params) <= set(case.params) \
                and re.search(k.pattern, text, re.S):
            return k.id
    return ""


# ----------------------------------------------------------------------------------- judging

def judge(case: Case) -> Verdict:
    raw = run(case)
    v = _judge(case, raw)
    v.seconds = raw.seconds
    if not v.passed:
        k = _known(case, v)
        if k:
            v.status, v.finding = "known", k
    return v


def _judge(case: Case, raw: Raw) -> Verdict:
    if raw.setup_error:
        return Verdict("skipped", message=raw.setup_error)
    fs = facts(case)
    if raw.error is not None:
        return _judge_error(case, raw, fs)
    problems = []
    if case.door == "numpy" and not raw.untouched:  # pymeshlab: _check_pymeshlab knows what may change
        problems.append("the call modified its input")
    must = [f.name for f in fs if f.must_reject]
    if must:
        problems.append(f"accepted input it must reject: {', '.join(must)}")
    try:
        problems += (_check_numpy(case, raw.result) if case.door == "numpy" else _check_pymeshlab(case, raw))
    except Exception as e:  # an invariant check that cannot even run is a broken result
        problems.append(f"result could not be checked: {type(e).__name__}: {e}")
    if not problems and case.door == "numpy" and case.scale_pow2 is not None:
        problems += _check_scale(case, raw.result)
    if not problems and case.door == "numpy" and threads_sampled(case):
        problems += _check_threads(case)
    return Verdict("fail" if problems else "ok", problems=problems)


def _judge_error(case: Case, raw: Raw, fs) -> Verdict:
    e = raw.error
    msg = str(e)
    if isinstance(e, KeyError) and e.args:
        msg = str(e.args[0])
    v = Verdict("error", exc=type(e).__name__, message=msg)
    problems = []
    if case.door == "numpy":
        expected = (ValueError, RuntimeError) + ((KeyError,) if case.progress == "raise" else ())
    else:
        # TypeError / ValueError: meshfilters.pymeshlab_plugin's check of the parameter types
        expected = pymeshlab_exceptions() + (RuntimeError, TypeError, ValueError)
    if not isinstance(e, expected):
        problems.append(f"unexpected exception type {type(e).__module__}.{type(e).__name__}")
    for pat in UNCLEAR:
        if re.search(pat, msg, re.I):
            problems.append(f"the message does not say what is wrong (matches {pat!r})")
            break
    kind = _named_kind(case, msg, fs)
    if kind is None:
        names = ", ".join(f.name for f in fs) or "none"
        problems.append(f"the message names none of the case's problems (facts: {names})")
    else:
        v.kind = kind
    if not raw.untouched:
        problems.append("the call modified its input before failing" if case.door == "numpy" else
                        "the failed call changed the MeshSet: " + "; ".join(same_meshset(raw.before, raw.after)))
    if problems:
        v.status, v.problems = "fail", problems
    return v


def pymeshlab_exceptions() -> tuple:
    """pymeshlab's own exception types (PyMeshLabException, InvalidEnumException, ...)."""
    import pymeshlab

    return tuple(t for t in vars(pymeshlab).values() if isinstance(t, type) and issubclass(t, Exception)
                 and t.__module__.startswith("pymeshlab"))


# When a message names several facts, the most specific one gives its kind.
_KIND_ORDER = ("parameter", "no mesh", "layer", "non-finite", "index", "topology", "degenerate", "input shape",
               "input type", "no faces", "cancelled", "callback error", "empty", "range")


def _named_kind(case: Case, msg: str, fs) -> str | None:
    rank = {k: i for i, k in enumerate(_KIND_ORDER)}
    for f in sorted(fs, key=lambda f: rank.get(f.kind, len(rank))):
        if re.search(f.pattern, msg, re.I):
            return f.kind
    if re.search(r"no vertex has a closed ring", msg) and not _has_interior_vertex(case):
        return "no_interior_vertex"  # the noise estimate (and automatic parameters) need one
    from meshfilters import _params

    for p in _params.spec(case.filter).params:
        if re.search(rf"\b{re.escape(p.name)}\b", msg) and re.search(_CONSTRAINT, msg, re.I):
            return "parameter"
    return None


def _has_interior_vertex(case: Case) -> bool:
    """Whether some vertex has a closed ring (every edge at it in exactly two faces, at least
    three of them) among the faces with three distinct corners and a non-zero area."""
    try:
        V = np.asarray(case.points, dtype=np.float64)
        F = np.asarray(case.faces, dtype=np.int64).reshape(-1, 3)
    except (TypeError, ValueError):
        return True
    if V.ndim != 2 or V.shape[1] != 3 or len(F) == 0 or F.min() < 0 or F.max() >= len(V):
        return True
    F = F[(F[:, 0] != F[:, 1]) & (F[:, 1] != F[:, 2]) & (F[:, 0] != F[:, 2])]
    with np.errstate(all="ignore"):
        a = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    F = F[np.linalg.norm(a, axis=1) > 0]
    if len(F) == 0:
        return False
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    edges, count = np.unique(E, axis=0, return_counts=True)
    bad = np.zeros(len(V), bool)
    bad[edges[count != 2].ravel()] = True
    valence = np.bincount(edges.ravel(), minlength=len(V))
    return bool(np.any(~bad & (valence >= 3)))


# ------------------------------------------------------------------------ numpy invariants

def _finite(x) -> bool:
    return bool(np.all(np.isfinite(np.asarray(x, dtype=np.float64))))


def _check_numpy(case: Case, r) -> list[str]:
    from meshfilters import DenoiseResult, SparsifyResult

    if isinstance(r, SparsifyResult):
        return check_sparsify(np.asarray(case.points, dtype=np.float64), r, case.params)
    if isinstance(r, DenoiseResult):
        return check_denoise(np.asarray(case.points, dtype=np.float64), np.asarray(case.faces), r)
    if isinstance(r, np.ndarray):
        V = np.asarray(case.points, dtype=np.float64)
        out = []
        if r.shape != V.shape:
            out.append(f"output shape {r.shape} != input {V.shape}")
        elif not _finite(r):
            out.append("output has NaN or infinite coordinates")
        return out
    if isinstance(r, dict) and "noise" in r:
        return check_noise_estimate(r)
    if isinstance(r, dict):
        return check_metrics(case, r)
    return [f"unexpected result type {type(r).__name__}"]


def check_sparsify(P: np.ndarray, r, params: dict) -> list[str]:
    out = []
    n = len(P)
    C = len(r.points)
    if r.points.ndim != 2 or r.points.shape[1] != P.shape[1]:
        out.append(f"points have shape {r.points.shape}, input {P.shape}")
    if not 1 <= C <= n:
        out.append(f"{C} output points for {n} input points")
    if not _finite(r.points):
        out.append("output points are not finite")
    if r.labels.shape != (n,):
        out.append(f"labels shape {r.labels.shape} for {n} points")
        return out
    if n and (r.labels.min() < 0 or r.labels.max() >= C):
        out.append(f"labels outside [0, {C})")
        return out
    counts = np.bincount(r.labels, minlength=C)
    if not np.array_equal(counts, r.sizes):
        out.append("sizes differ from the label counts")
    if (counts == 0).any():
        out.append(f"{int((counts == 0).sum())} parts have no point")
    rep = r.representatives
    if rep.shape != (C,) or (C and (rep.min() < 0 or rep.max() >= n)):
        out.append("representatives are not point indices, one per part")
    elif C and not np.array_equal(r.labels[rep], np.arange(C)):
        out.append("a representative is not a member of its part")
    if params.get("representative") in ("nearest_input", 1) and rep.shape == (C,) and not np.array_equal(r.points, P[rep]):
        out.append("representative=nearest_input but the points are not the representatives' coordinates")
    if not _finite(r.energy):
        out.append(f"energy not finite: {r.energy[:5]}")
    if len(r.energy) != r.iterations + 1:
        out.append(f"energy has {len(r.energy)} entries for {r.iterations} iterations (documented: iterations + 1)")
    for name in ("alpha", "scale"):
        x = getattr(r, name)
        if not (math.isfinite(x) and x >= 0):
            out.append(f"{name} = {x}")
    if not r.scale > 0:
        out.append(f"scale = {r.scale}")
    return out


def check_denoise(V: np.ndarray, F: np.ndarray, r) -> list[str]:
    out = []
    if r.V.shape != V.shape:
        out.append(f"V shape {r.V.shape} != input {V.shape}")
    elif not _finite(r.V):
        out.append("V has NaN or infinite coordinates")
    if r.normals.shape != (len(F), 3) or not _finite(r.normals):
        out.append("normals not finite or not #F by 3")
    elif len(F) and np.abs(np.linalg.norm(r.normals, axis=1) - 1).max() > 1e-6:
        out.append("normals are not unit vectors")
    if not _finite(r.energy) or not _finite(r.change) or not _finite(r.vertex_energy):
        out.append("energy or change not finite")
    if r.iterations < 1 or len(r.energy) != r.iterations:
        out.append(f"{r.iterations} iterations, {len(r.energy)} energies")
    if not -1 <= r.flipped_vs_filtered <= len(F):
        out.append(f"flipped_vs_filtered = {r.flipped_vs_filtered}")
    if r.method == "normals_only" and r.V.shape == V.shape and not np.array_equal(r.V, V):
        out.append("normals_only moved the vertices")
    isolated = np.setdiff1d(np.arange(len(V)), np.asarray(F).ravel())
    if len(isolated) and r.V.shape == V.shape:
        # they come back through the normalisation (v - c) / h * h + c: an ulp of drift is fine
        tol = 1e-12 * max(np.abs(V).max(), 1e-300)
        if np.abs(r.V[isolated] - V[isolated]).max() > tol:
            out.append("isolated vertices moved (documented to stay in place)")
    return out


def check_noise_estimate(d: dict) -> list[str]:
    """compute_noise_estimate: every value finite and non-negative, at least one vertex used."""
    out = [f"{k} = {v}" for k, v in d.items() if not (math.isfinite(float(v)) and float(v) >= 0)]
    if not out and d.get("vertices_used", 0) < 1:
        out.append(f"vertices_used = {d.get('vertices_used')} (an estimate from no vertex)")
    return out


def check_metrics(case: Case, d: dict) -> list[str]:
    out = []
    F = np.asarray(case.faces)
    Fr = case.reference[1]
    same_f = Fr is not None and F.shape == np.shape(Fr) and np.array_equal(F, Fr)
    for key in ("msae", "mean_angle_deg", "ev2", "ev2_relative", "foldovers", "d_global", "d_local"):
        if key not in d:
            out.append(f"missing {key}")
            continue
        x = float(d[key])
        if not math.isfinite(x):
            out.append(f"{key} = {x}")
        elif key in ("msae", "mean_angle_deg", "foldovers") and x == -1:
            if same_f:
                out.append(f"{key} = -1 (the sentinel for another connectivity) with F == F_ref")
        elif key == "msae" and not 0 <= x <= math.pi ** 2 + 1e-9:
            out.append(f"msae = {x} outside [0, pi^2]")
        elif key == "mean_angle_deg" and not 0 <= x <= 180 + 1e-9:
            out.append(f"mean_angle_deg = {x} outside [0, 180]")
        elif key == "foldovers" and not 0 <= x <= len(F):
            out.append(f"foldovers = {x} outside [0, #F]")
        elif key in ("ev2", "ev2_relative") and x < 0:
            out.append(f"{key} = {x} < 0")
        elif key in ("d_global", "d_local") and not 0 <= x <= 1:
            out.append(f"{key} = {x} outside [0, 1]")
    V = np.asarray(case.points, dtype=np.float64)
    if same_f and np.array_equal(V, case.reference[0]) and not out:
        if d["msae"] != 0 or d["foldovers"] != 0:
            out.append(f"a mesh compared with itself: msae {d['msae']}, foldovers {d['foldovers']}")
        if d["ev2"] > 1e-9 * (np.abs(V).max() or 1):
            out.append(f"a mesh compared with itself: ev2 {d['ev2']}")
    return out


def _check_scale(case: Case, r) -> list[str]:
    """The same call on the input divided by 2^k gives this output divided by 2^k, exactly."""
    from meshfilters import DenoiseResult, SparsifyResult

    k = case.scale_pow2
    P = case.points
    if not (isinstance(P, np.ndarray) and P.dtype == np.float64 and np.isfinite(P).all()):
        return []
    ref = None
    if case.reference is not None:
        ref = (np.ldexp(case.reference[0], -k), case.reference[1])
    fn, args, kwargs = numpy_call(case, points=np.ldexp(P, -k), reference=ref)
    try:
        r0 = fn(*args, **kwargs)
    except Exception as e:
        return [f"x 2^{k} succeeds but the unscaled input fails: {type(e).__name__}: {e}"]
    what = f"input x 2^{k}"
    if isinstance(r, SparsifyResult):
        out = []
        if not np.array_equal(r.labels, r0.labels):
            out.append(f"{what} gives other labels ({len(r.points)} parts, unscaled {len(r0.points)})")
        elif not np.allclose(r.points, np.ldexp(r0.points, k), rtol=1e-12, atol=0):
            out.append(f"{what}: the points are not the unscaled points x 2^{k}")
        return out
    if isinstance(r, DenoiseResult):
        if r.iterations != r0.iterations or not np.allclose(r.V, np.ldexp(r0.V, k), rtol=1e-9,
                                                            atol=1e-9 * np.ldexp(1.0, k) * (np.abs(r0.V).max() or 1)):
            return [f"{what}: V is not the unscaled result x 2^{k} ({r.iterations} vs {r0.iterations} iterations)"]
        return []
    if isinstance(r, np.ndarray):
        if not np.allclose(r, np.ldexp(r0, k), rtol=1e-9, atol=1e-9 * np.ldexp(1.0, k) * (np.abs(r0).max() or 1)):
            return [f"{what}: the output is not the unscaled output x 2^{k}"]
        return []
    if isinstance(r, dict):
        out = []
        lengths = {"ev2", "sigma", "mean_edge", "clean_mean_edge"}  # absolute lengths scale with the input
        for key, x in r.items():
            y = r0[key] * (2.0 ** k if key in lengths else 1.0)
            if not math.isclose(float(x), float(y), rel_tol=1e-9, abs_tol=1e-12 * (2.0 ** k if key in lengths else 1)):
                out.append(f"{what}: {key} = {x}, unscaled {r0[key]}")
        return out
    return []


#: One successful numpy case in this many is run again with threads=1 and threads=2, which must
#: give the same bits (the core's determinism promise); MF_FUZZ_THREADS_EVERY=1 checks them all.
THREADS_EVERY = int(os.environ.get("MF_FUZZ_THREADS_EVERY", "8"))


def threads_sampled(case: Case) -> bool:
    """A fixed fraction of the cases, chosen by their content (the same cases in every run)."""
    return zlib.crc32(pickle.dumps((case.filter, case.params, case.how, fingerprint(case.points)))) % THREADS_EVERY == 0


def _result_bits(r):
    """Everything a result says except its timings, bit for bit."""
    if isinstance(r, dict):
        return fingerprint([(k, v) for k, v in sorted(r.items()) if "second" not in k])
    if hasattr(r, "__dataclass_fields__"):
        return fingerprint([(k, getattr(r, k)) for k in r.__dataclass_fields__ if "second" not in k])
    return fingerprint(r)


def _check_threads(case: Case) -> list[str]:
    from .fuzz_doors import numpy_entry_takes_threads

    if not numpy_entry_takes_threads(case):
        return []
    fn, args, kwargs = numpy_call(case)
    bits = []
    for t in (1, 2):
        try:
            bits.append(_result_bits(fn(*args, **dict(kwargs, threads=t))))
        except Exception as e:
            return [f"threads={t} fails where the case succeeded: {type(e).__name__}: {e}"]
    return [] if bits[0] == bits[1] else ["threads=1 and threads=2 give different results (not bit-identical)"]


# -------------------------------------------------------------------- pymeshlab invariants

def _check_pymeshlab(case: Case, raw: Raw) -> list[str]:
    from meshfilters import _params

    spec = _params.spec(case.filter)
    b, a = raw.before, raw.after
    res = raw.result if isinstance(raw.result, dict) else {}
    out = []
    huge = float(np.abs(np.asarray(b["layers"][b["current"]]["V"], dtype=np.float64)).max(initial=0)) > 1e300
    for key, x in res.items():
        if key == "scale" and huge and x == math.inf:
            continue  # the mean edge of a mesh at 1e308 is not a double (numpy's check allows it too)
        if isinstance(x, (int, float)) and not math.isfinite(float(x)):
            out.append(f"result {key} = {x}")
    cur = b["current"]
    inp = b["layers"][cur]
    if spec.kind == "generate":
        if a["count"] != b["count"] + 1:
            return out + [f"a generate filter made {a['count'] - b['count']} layers"]
        new = a["layers"][a["current"]]
        n, C = len(inp["V"]), len(new["V"])
        if not 1 <= C <= n:
            out.append(f"{C} output points for {n} input points")
        if not _finite(new["V"]):
            out.append("the new layer has NaN or infinite coordinates")
        if res.get("components", C) != C or res.get("points", n) != n:
            out.append(f"result dict {res} does not match the layers ({n} -> {C})")
        q = a["layers"][cur]["quality"]
        if q is None or len(q) != n or not np.array_equal(q, np.round(q)) or (n and (q.min() < 0 or q.max() >= C)):
            out.append("the input layer's labels (vertex quality) are not integers in [0, #parts)")
        elif len(np.unique(q)) != C:  # every part has a point
            out.append(f"the input layer's vertex quality takes {len(np.unique(q))} values for {C} parts "
                       "(it should be the labels)")
        if not np.array_equal(a["layers"][cur]["V"], inp["V"]) or not np.array_equal(a["layers"][cur]["F"], inp["F"]):
            out.append("a generate filter moved the input vertices or changed its faces")
        others = {i: l for i, l in b["layers"].items() if i != cur}
        out += [f"layer {i} changed" for i, l in others.items() if not _same(l, a["layers"].get(i))]
        return out
    if a["count"] != b["count"] or a["current"] != cur:
        out.append(f"layers {b['count']} -> {a['count']}, current {cur} -> {a['current']}")
        return out
    after = a["layers"][cur]
    if spec.kind == "apply":
        if after["V"].shape != inp["V"].shape:
            out.append(f"V shape {inp['V'].shape} -> {after['V'].shape}")
        elif not _finite(after["V"]):
            out.append("V has NaN or infinite coordinates")
        if not np.array_equal(after["F"], inp["F"]):
            out.append("F changed")
        if case.filter.startswith("apply_normal_"):  # pymeshlab's naming: changes normals, not coordinates
            if not np.array_equal(after["V"], inp["V"]):
                out.append("a normal filter moved the vertices")
            if after["N"] is None or not _finite(after["N"]):
                out.append("face normals not finite")
    else:
        diff = same_meshset(b, a)
        if diff:
            out.append("a compute filter changed the MeshSet: " + "; ".join(diff))
    out += [f"layer {i} changed" for i, l in b["layers"].items() if i != cur and not _same(l, a["layers"].get(i))]
    return out


def _same(x, y) -> bool:
    return y is not None and fingerprint([x["V"], x["F"], x["label"]]) == fingerprint([y["V"], y["F"], y["label"]])
