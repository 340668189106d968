"""The MeshLab plugin inside pymeshlab: loads, lists its filters, matches the numpy path, and
never takes the process down. In CI (CI=true) a missing plugin is a failure, not a skip."""
from __future__ import annotations


import numpy as np
import pytest

import meshfilters as mf
from meshfilters import _core, _params, pymeshlab_plugin

from helpers import IN_CI  # noqa: E402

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
    # In a fresh process: once any filter has raised in this one (other tests make them fail on
    # purpose), pymeshlab's print_filter_parameter_list prints nothing (seen with pymeshlab
    # 2025.7 and its own filters too).
    import subprocess
    import sys

    code = ("import pymeshlab; from meshfilters import pymeshlab_plugin; pymeshlab_plugin.load(fallback=False); "
            "pymeshlab.print_filter_parameter_list('generate_cut_pursuit_sparsification')")
    out = subprocess.run([sys.executable, "-P", "-c", code], capture_output=True, text=True, timeout=120,
                         check=True).stdout
    for p in _params.spec("generate_cut_pursuit_sparsification").params:
        assert p.name in out


def test_sparsification_matches_numpy_path(plugin, bunny):
    ms = cloud_set(bunny)
    info = ms.generate_cut_pursuit_sparsification(alpha=1.0)
    r = mf.sparsify(bunny, alpha=1.0)
    assert ms.mesh_number() == 2 and ms.current_mesh().label() == "cloud (cut pursuit)"
    assert info["components"] == len(r.points) and info["points"] == len(bunny)
    assert info["iterations"] == r.iterations and info["energy"] == pytest.approx(r.energy[-1], rel=1e-12)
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


@pytest.mark.parametrize("filter_name", _core.denoise_filters())
def test_denoising_filters_match_the_core(plugin, filter_name):
    from meshfilters import samples

    V, F = samples.stepped_block()
    Vn = samples.gaussian_noise(V, F, 0.3, seed=1)
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(V, F), "clean")
    ms.add_mesh(pymeshlab.Mesh(Vn, F), "noisy")
    info = getattr(ms, filter_name)()
    ref = _core.denoise(filter_name, Vn, F.astype(np.int32))
    assert info["iterations"] == ref["iterations"] and info["energy"] == ref["energy"][-1]
    np.testing.assert_array_equal(ms.current_mesh().vertex_matrix(), ref["V"])
    err = ms.compute_denoising_error(reference_mesh=0)
    core_err = _core.denoising_error(ms.current_mesh().vertex_matrix(), F.astype(np.int32), V, F.astype(np.int32))
    assert err["msae"] == pytest.approx(core_err["msae"], rel=1e-12)
    assert 0 < err["msae"] < _core.denoising_error(Vn, F.astype(np.int32), V, F.astype(np.int32))["msae"]


def test_mesh_filters_refuse_a_point_cloud(plugin):
    ms = cloud_set(np.random.default_rng(0).normal(size=(100, 3)))
    with pytest.raises(pymeshlab.PyMeshLabException):
        ms.apply_coord_high_order_normal_denoising()
    assert ms.mesh_number() == 1


def test_numpy_fallback_gives_the_same_result(plugin, bunny):
    import importlib

    ms = cloud_set(bunny)
    ms.generate_cut_pursuit_sparsification(alpha=2.0)
    plugin_points = ms.current_mesh().vertex_matrix().copy()
    fallback = importlib.import_module("meshfilters.pymeshlab_plugin")._FALLBACKS["generate_cut_pursuit_sparsification"]
    ms2 = cloud_set(bunny)
    info = fallback(ms2, alpha=2.0)
    assert ms2.current_mesh().label() == "cloud (cut pursuit)" and info["components"] == len(plugin_points)
    np.testing.assert_array_equal(ms2.current_mesh().vertex_matrix(), plugin_points)
    np.testing.assert_array_equal(ms2.mesh(0).vertex_custom_scalar_attribute_array("cut_pursuit_label"),
                                  ms.mesh(0).vertex_custom_scalar_attribute_array("cut_pursuit_label"))
    np.testing.assert_array_equal(ms2.current_mesh().vertex_custom_scalar_attribute_array("source_index"),
                                  ms.current_mesh().vertex_custom_scalar_attribute_array("source_index"))
    # the labels are the input layer's vertex quality too, as with the plugin (found by fuzzing
    # the fallback: it left the quality at 0)
    np.testing.assert_array_equal(ms2.mesh(0).vertex_scalar_array(), ms.mesh(0).vertex_scalar_array())
    assert len(np.unique(ms2.mesh(0).vertex_scalar_array())) == info["components"]


def test_target_count_and_representatives_through_the_plugin(plugin, bunny):
    ms = cloud_set(bunny)
    info = ms.generate_cut_pursuit_sparsification(target_points=3000, representative="nearest_input")
    r = mf.sparsify(bunny, target_points=3000, representative="nearest_input")
    assert info["target_reached"] and info["components"] == len(r.points) and info["solves"] == r.solves
    np.testing.assert_array_equal(ms.current_mesh().vertex_matrix(), bunny[r.representatives])
    src = ms.current_mesh().vertex_custom_scalar_attribute_array("source_index").astype(np.int64)
    np.testing.assert_array_equal(src, r.representatives)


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
