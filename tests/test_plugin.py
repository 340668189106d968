"""The MeshLab plugin inside pymeshlab: loads, lists its filters, matches the numpy path, and
never takes the process down. In CI (CI=true) a missing plugin is a failure, not a skip."""
from __future__ import annotations


import numpy as np
import pytest

import meshfilters as mf
from meshfilters import _params, pymeshlab_plugin

from support.helpers import IN_CI  # noqa: E402

pymeshlab = pytest.importorskip("pymeshlab")


@pytest.fixture(scope="module")
def plugin():
    if pymeshlab_plugin.plugin_path() is None:
        msg = "the MeshLab plugin was not built (no MeshLab SDK at build time)"
        if IN_CI:
            pytest.fail(msg)
        pytest.skip(msg)
    assert pymeshlab_plugin.load(fallback=False) == "plugin"
    return pymeshlab_plugin.plugin_path()


def cloud_set(P):
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=P), "cloud")
    return ms


def test_every_filter_is_listed_and_bound(plugin):
    listed = set(pymeshlab.filter_list())
    for name in _params.filters():
        assert name in listed, name
        assert callable(getattr(pymeshlab.MeshSet, name))


def test_parameters_match_the_declaration(plugin):
    # Every filter's parameters as pymeshlab sees them (names, order, defaults) against the
    # registry. In a fresh process: once any filter has raised in this one (other tests make them
    # fail on purpose), pymeshlab's parameter listings come back empty (pymeshlab 2025.7).
    import json
    import subprocess
    import sys

    code = ("import json, numpy as np, pymeshlab; from meshfilters import pymeshlab_plugin, _params; "
            "pymeshlab_plugin.load(fallback=False); ms = pymeshlab.MeshSet(); "
            "ms.add_mesh(pymeshlab.Mesh(np.eye(3), np.array([[0, 1, 2]], dtype=np.int32))); "
            "print(json.dumps({n: ms.filter_parameter_values(n) for n in _params.filters()}))")
    out = subprocess.run([sys.executable, "-P", "-c", code], capture_output=True, text=True, timeout=120,
                         check=True).stdout
    seen = json.loads(out)
    for f in _params.filters().values():
        values = seen[f.name]
        assert list(values) == [p.python_name for p in f.params], f.name
        for p in f.params:
            got = values[p.python_name]
            if p.type == "mesh":
                assert got == 0, (f.name, p.name)  # the current layer
            elif p.automatic:
                assert got == "auto", (f.name, p.name)
            elif p.type == "float":  # MeshLab keeps real parameters as 32-bit floats
                assert got == float(np.float32(p.default)), (f.name, p.name, got, p.default)
            else:
                assert got == p.default and type(got) is (bool if p.type == "bool" else int), (f.name, p.name, got)


def test_result_dict_is_the_declared_summary(plugin, bunny):
    ms = cloud_set(bunny[:2000])
    f = _params.spec("generate_cut_pursuit_sparsification")
    info = ms.generate_cut_pursuit_sparsification(alpha=1.0)
    declared = {o.name for o in f.outputs if o.role == "value" and o.scalar}
    texts = {o.name for o in f.outputs if o.type == "str"}  # left out when empty
    assert set(info) <= declared and declared - set(info) <= texts
    for o in f.outputs:
        if o.name in info:
            assert isinstance(info[o.name], {"int": int, "float": float, "bool": bool, "str": str}[o.type]), o.name


def test_sparsification_matches_numpy_path(plugin, bunny):
    ms = cloud_set(bunny)
    info = ms.generate_cut_pursuit_sparsification(alpha=1.0)
    r = mf.sparsify(bunny, alpha=1.0)
    assert ms.mesh_number() == 2 and ms.current_mesh().label() == "cloud (cut pursuit)"
    assert info["components"] == len(r.points) and info["input_points"] == len(bunny)
    assert info["iterations"] == r.iterations and info["final_energy"] == pytest.approx(r.energy[-1], rel=1e-12)
    np.testing.assert_array_equal(ms.current_mesh().vertex_matrix(), r.points)
    labels = ms.mesh(0).vertex_custom_scalar_attribute_array("cut_pursuit_label")
    np.testing.assert_array_equal(labels.astype(np.int64), r.labels)
    np.testing.assert_array_equal(ms.mesh(0).vertex_scalar_array().astype(np.int64), r.labels)


def test_dragon_plugin_equals_numpy(plugin, dragon_points):
    ms = cloud_set(dragon_points)
    ms.generate_cut_pursuit_sparsification(alpha=10.0)
    r = mf.sparsify(dragon_points, alpha=10.0)
    np.testing.assert_array_equal(ms.current_mesh().vertex_matrix(), r.points)


@pytest.mark.parametrize("points, params, message", [
    (np.random.default_rng(0).normal(size=(50, 3)), {"alpha": -1.0}, "alpha"),
    (np.random.default_rng(0).normal(size=(5, 3)), {"k": 8}, "smaller than the number of points"),
    (np.array([[np.nan, 0, 0], [1, 2, 3], [3, 4, 5], [0, 1, 0]]), {"k": 2}, "NaN"),
])
def test_bad_input_raises_and_leaves_the_document(plugin, points, params, message):
    ms = cloud_set(points)
    before = ms.current_mesh().vertex_matrix().copy()
    with pytest.raises(pymeshlab.PyMeshLabException, match=message):
        ms.generate_cut_pursuit_sparsification(**params)
    assert ms.mesh_number() == 1
    np.testing.assert_array_equal(ms.current_mesh().vertex_matrix(), before, strict=True)
    # The process survived and the filter still works.
    ok = cloud_set(np.random.default_rng(1).normal(size=(200, 3)))
    ok.generate_cut_pursuit_sparsification(alpha=1.0)
    assert ok.mesh_number() == 2


@pytest.mark.parametrize("filter_name", [f.name for f in _params.for_function("denoise")])
def test_denoising_filters_match_the_core(plugin, filter_name):
    from meshfilters import samples

    V, F = samples.stepped_block()
    Vn = samples.gaussian_noise(V, F, 0.3, seed=1)
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(V, F), "clean")
    ms.add_mesh(pymeshlab.Mesh(Vn, F), "noisy")
    info = getattr(ms, filter_name)()
    ref = _params.run(filter_name, Vn, F.astype(np.int32), {})
    assert info["iterations"] == ref["iterations"] and info["final_energy"] == ref["energy"][-1]
    if _params.spec(filter_name).outputs_in("face_normals"):
        np.testing.assert_allclose(ms.current_mesh().face_normal_matrix(), ref["normals"], rtol=0, atol=1e-15)
        np.testing.assert_array_equal(ms.current_mesh().vertex_matrix(), Vn)
        return
    np.testing.assert_array_equal(ms.current_mesh().vertex_matrix(), ref["V"])
    err = ms.compute_denoising_error(reference_mesh=0)
    core_err = mf.denoising_error(ms.current_mesh().vertex_matrix(), F, V, F)
    assert err == core_err
    assert 0 < err["msae"] < mf.denoising_error(Vn, F, V, F)["msae"]


def test_mesh_filters_refuse_a_point_cloud(plugin):
    ms = cloud_set(np.random.default_rng(0).normal(size=(100, 3)))
    with pytest.raises(pymeshlab.PyMeshLabException):
        ms.apply_coord_high_order_normal_denoising()
    assert ms.mesh_number() == 1


# One input per filter for the parity test: the noisy stepped block for mesh filters (the clean
# one as layer 0, the reference of compute_denoising_error), a small torus cloud otherwise.
PARITY_PARAMS = {
    "generate_cut_pursuit_sparsification": [{"alpha": 2.0}, {"alpha": 2.0, "color_by_component": True},
                                            {"target_points": 300, "regularization": "tv", "reduced": "l2"}],
    "apply_coord_l0_denoising": [{}, {"lambda_": 0.01, "folding_free_update": True}],
    "compute_denoising_error": [{"reference_mesh": 0}],
}


def _parity_set(f):
    from meshfilters import samples

    ms = pymeshlab.MeshSet()
    if f.needs_faces:
        V, F = samples.stepped_block(12, 6, 8, 6, 4)
        ms.add_mesh(pymeshlab.Mesh(V, F), "clean")
        ms.add_mesh(pymeshlab.Mesh(samples.gaussian_noise(V, F, 0.3, seed=1), F), "noisy.ply")
    else:
        ms.add_mesh(pymeshlab.Mesh(samples.torus_cloud(3000)), "cloud.ply")
    return ms


def _document(ms, f):
    """What a filter may change, layer by layer: positions, normals, quality, colours, the declared attributes."""
    out = []
    for i in range(ms.mesh_number()):
        m = ms.mesh(i)
        layer = {"label": m.label(), "V": m.vertex_matrix(), "FN": m.face_normal_matrix() if m.face_number() else None,
                 "VN": m.vertex_normal_matrix(), "Q": m.vertex_scalar_array() if m.has_vertex_scalar() else None,
                 "C": m.vertex_color_matrix() if m.has_vertex_color() else None}
        for o in f.outputs_in("vertex_attribute", "layer_attribute"):
            try:
                layer[o.attribute] = m.vertex_custom_scalar_attribute_array(o.attribute)
            except Exception:  # not on this layer
                pass
        out.append(layer)
    return out


@pytest.mark.parametrize("case", [(n, p) for n in _params.filters() for p in PARITY_PARAMS.get(n, [{}])],
                         ids=lambda c: f"{c[0]}-{'-'.join(c[1]) or 'defaults'}")
def test_numpy_fallback_equals_the_plugin(plugin, case):
    """Every filter through the numpy fallback: the same result dict and the same document as
    through the plugin (timings aside)."""
    name, params = case
    f = _params.spec(name)
    ms, ms2 = _parity_set(f), _parity_set(f)
    info = getattr(ms, name)(**params) or {}  # pymeshlab gives None for an empty dict
    info2 = pymeshlab_plugin.fallback(name)(ms2, **params) or {}
    timing = {k for k in info if k.startswith("seconds")}
    assert set(info) == set(info2)
    assert {k: v for k, v in info.items() if k not in timing} == {k: v for k, v in info2.items() if k not in timing}
    ref, got = _document(ms, f), _document(ms2, f)
    assert len(ref) == len(got) and ms.current_mesh_id() == ms2.current_mesh_id()
    for a, b in zip(ref, got):
        assert a.keys() == b.keys() and a["label"] == b["label"]
        for k in a:
            if k != "label" and a[k] is not None:
                # positions, labels and colours exactly; normals as MeshLab recomputes them from them
                tol = 1e-12 if k in ("VN", "FN") else 0
                np.testing.assert_allclose(b[k], a[k], rtol=0, atol=tol, err_msg=f"{name} {a['label']} {k}")
            else:
                assert b[k] is None or k == "label", (name, k)



@pytest.mark.parametrize("name", ["generate_cut_pursuit_sparsification", "generate_octree_sparsification",
                                  "apply_coord_high_order_normal_denoising"])
def test_the_fallback_runs_twice_on_one_layer_as_the_plugin_does(plugin, name):
    """The README's second run (issue 18: the fallback failed with "already has a custom attribute
    cut_pursuit_label"): the same filter again on the input layer gives the plugin's document."""
    f = _params.spec(name)
    ms, ms2 = _parity_set(f), _parity_set(f)
    for _ in range(2):
        ms.set_current_mesh(ms.mesh_number() - 1 if f.needs_faces else 0)
        ms2.set_current_mesh(ms2.mesh_number() - 1 if f.needs_faces else 0)
        getattr(ms, name)()
        pymeshlab_plugin.fallback(name)(ms2)
    ref, got = _document(ms, f), _document(ms2, f)
    assert len(ref) == len(got) == ms.mesh_number() and [a["label"] for a in ref] == [b["label"] for b in got]
    for a, b in zip(ref, got):
        for k in ("V", "Q") + tuple(o.attribute for o in f.outputs_in("vertex_attribute", "layer_attribute")):
            if a.get(k) is not None:
                np.testing.assert_allclose(b[k], a[k], rtol=0, atol=1e-12, err_msg=f"{name} {a['label']} {k}")


def test_target_count_and_representatives_through_the_plugin(plugin, bunny):
    ms = cloud_set(bunny)
    info = ms.generate_cut_pursuit_sparsification(target_points=3000, representative="nearest_input")
    r = mf.sparsify(bunny, target_points=3000, representative="nearest_input")
    assert info["target_reached"] and info["components"] == len(r.points) and info["solves"] == r.solves
    np.testing.assert_array_equal(ms.current_mesh().vertex_matrix(), bunny[r.representatives])
    src = ms.current_mesh().vertex_custom_scalar_attribute_array("source_index").astype(np.int64)
    np.testing.assert_array_equal(src, r.representatives)


@pytest.mark.parametrize("door", ["plugin", "fallback"])
@pytest.mark.parametrize("representative", ["nearest_input", "mean"])
def test_the_new_layer_carries_its_source_points_attributes(plugin, bunny, representative, door):
    """Colours, normals and quality of a cloud reach the new layer, as the CLI writes them: each
    point takes those of its source input point with nearest_input, its part's means (normals:
    the normalised mean) with mean; the input layer keeps its own colours. The numpy fallback
    the same (both through the core's part_attributes)."""
    rng = np.random.default_rng(5)
    colors = np.c_[rng.uniform(0, 1, (len(bunny), 3)), np.ones(len(bunny))]
    normals = rng.normal(size=bunny.shape)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    quality = rng.uniform(0, 10, len(bunny))
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=bunny, v_normals_matrix=normals, v_color_matrix=colors,
                               v_scalar_array=quality), "cloud")
    before = ms.mesh(0).vertex_color_matrix().copy()
    run = ms.generate_cut_pursuit_sparsification if door == "plugin" else \
        lambda **kw: pymeshlab_plugin.fallback("generate_cut_pursuit_sparsification")(ms, **kw)
    run(target_points=2000, representative=representative)
    layer = ms.current_mesh()
    src = layer.vertex_custom_scalar_attribute_array("source_index").astype(np.int64)
    assert len(src) == layer.vertex_number() > 1000
    if representative == "nearest_input":
        want_c, want_n, want_q = before[src], normals[src], quality[src]
    else:
        labels = ms.mesh(0).vertex_custom_scalar_attribute_array("cut_pursuit_label").astype(np.int64)
        count = np.bincount(labels)[:, None]
        mean = lambda a: np.stack([np.bincount(labels, weights=c) for c in np.atleast_2d(a.T)], axis=1) / count
        want_c, want_q = np.round(mean(before) * 255) / 255, mean(quality)[:, 0]
        want_n = mean(normals)
        want_n /= np.linalg.norm(want_n, axis=1, keepdims=True)
        assert count.max() > 1
    np.testing.assert_allclose(layer.vertex_color_matrix(), want_c, atol=1.01 / 255)
    np.testing.assert_allclose(layer.vertex_normal_matrix(), want_n, atol=1e-6)
    np.testing.assert_allclose(layer.vertex_scalar_array(), want_q, rtol=1e-6)
    np.testing.assert_array_equal(ms.mesh(0).vertex_color_matrix(), before)


@pytest.mark.parametrize("representative", ["nearest_input", "mean"])
def test_the_new_layer_carries_custom_scalars(plugin, representative):
    """A custom per-vertex scalar of the input (any name) reaches the plugin's new layer: the
    source point's value, or the part's mean; the filter's own source_index wins over a carried one."""
    rng = np.random.default_rng(9)
    from meshfilters import samples

    P = samples.torus_cloud(3000)
    ms = pymeshlab.MeshSet()
    m = pymeshlab.Mesh(vertex_matrix=P)
    intensity = rng.uniform(0, 100, len(P))
    m.add_vertex_custom_scalar_attribute(intensity, "intensity")
    m.add_vertex_custom_scalar_attribute(np.full(len(P), -7.0), "source_index")
    ms.add_mesh(m, "cloud")
    ms.generate_cut_pursuit_sparsification(alpha=2.0, representative=representative)
    layer = ms.current_mesh()
    src = layer.vertex_custom_scalar_attribute_array("source_index").astype(np.int64)
    assert src.min() >= 0
    labels = ms.mesh(0).vertex_custom_scalar_attribute_array("cut_pursuit_label").astype(np.int64)
    want = intensity[src] if representative == "nearest_input" else \
        np.bincount(labels, weights=intensity) / np.bincount(labels)
    np.testing.assert_allclose(layer.vertex_custom_scalar_attribute_array("intensity"), want, rtol=1e-6)


def test_a_failed_filter_does_not_crash_a_later_save(plugin, tmp_path):
    """pymeshlab 2025.7 keeps a pointer to the log of the MeshSet a plugin filter failed on; once
    that MeshSet is freed, the next log call (here: saving) crashed the process. load() wraps the
    plugin's filters to reset it (pymeshlab_plugin._healing). In a child: a crash is a signal."""
    import subprocess
    import sys
    import textwrap

    code = textwrap.dedent(f"""
        import gc, numpy as np, pymeshlab
        from meshfilters import pymeshlab_plugin, samples
        assert pymeshlab_plugin.load(fallback=False) == "plugin"
        V, F = samples.torus()
        for i in range(5):
            ms = pymeshlab.MeshSet()
            ms.add_mesh(pymeshlab.Mesh(V, F))
            try:
                ms.apply_coord_high_order_normal_denoising(alpha=-1.0)
            except pymeshlab.PyMeshLabException:
                pass
            del ms
            gc.collect()
            out = pymeshlab.MeshSet()
            out.add_mesh(pymeshlab.Mesh(V, F.astype(np.int32)))
            out.save_current_mesh({str(tmp_path)!r} + f"/m{{i}}.ply")
        print("survived")
    """)
    r = subprocess.run([sys.executable, "-P", "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and "survived" in r.stdout, (r.returncode, r.stderr[-2000:])
