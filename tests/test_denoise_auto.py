"""Automatic parameters of the denoisers (auto_params.h, docs/denoising_auto.md) and the noise
estimate filter, through every front door: chosen from the mesh when not given, recorded in the
result, deterministic, the same in numpy, pymeshlab and the CLI; explicit values win; the old
fixed defaults are reached by naming them."""
from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import meshfilters as mf
from meshfilters import _params, pymeshlab_plugin, samples
from meshfilters.denoise import METHODS

from support.helpers import IN_CI

WHO = METHODS["high_order"]


@pytest.fixture(scope="module")
def noisy():
    # A block (flat sides, sharp edges) with Gaussian noise of 0.3 h in random directions:
    # about 0.17 along the normals, where the automatic values differ from the old defaults.
    V, F = samples.stepped_block()
    return samples.gaussian_noise(V, F, 0.3, seed=3), F.astype(np.int32)


def _chosen(text):
    return dict(kv.split("=") for kv in text.split())


def test_every_denoiser_has_automatic_parameters_with_their_old_defaults():
    fixed = {"alpha": 10.0, "r_p": 3.0, "dynamic_weights": True, "sigma_r": 0.35, "normal_iterations": 20,
             "lambda": 0.0, "unfold_normals": False, "max_iterations": 100}
    for method, name in METHODS.items():
        auto = [p for p in _params.spec(name).params if p.automatic]
        assert auto, method
        for p in auto:
            assert p.python_default is None  # Python: None = automatic
            assert p.fixed_default == pytest.approx(fixed[p.name]), (method, p.name)


def test_chosen_from_the_estimate_and_recorded(noisy):
    Vn, F = noisy
    r = mf.denoise(Vn, F)
    est = mf.estimate_noise(Vn, F)
    # The level read: the robust estimate, or the RMS one when isolated spikes say impulses.
    level = max(est["noise"], est["noise_rms"]) if est["spike_fraction"] > 0.007 else est["noise"]
    assert r.noise_estimate == pytest.approx(level, rel=1e-12)
    chosen = _chosen(r.auto_parameters)
    assert set(chosen) == {"alpha", "r_p", "dynamic_weights", "max_iterations", "unfold_normals"}
    assert float(chosen["alpha"]) == pytest.approx(min(10, max(3, 1.2 / level)), rel=1e-3)
    assert int(chosen["max_iterations"]) == (300 if level >= 0.2 else 100)
    # The automatic values are those of the rule, so naming them (unrounded) gives the same bits.
    same = mf.denoise(Vn, F, alpha=min(10.0, max(3.0, 1.2 / level)), r_p=float(chosen["r_p"]),
                      dynamic_weights=chosen["dynamic_weights"] == "1", unfold_normals=chosen["unfold_normals"] == "1",
                      max_iterations=int(chosen["max_iterations"]))
    assert r.iterations == same.iterations
    np.testing.assert_array_equal(same.V, r.V)
    # Deterministic, for any thread count.
    np.testing.assert_array_equal(mf.denoise(Vn, F, threads=1).V, mf.denoise(Vn, F, threads=2).V)


def test_strong_noise_runs_more_alm_iterations():
    # Revision 7: from a level of 0.2 the ALM runs 300 iterations (it does not reach eps there);
    # max_iterations=100 named gives the old result.
    V, F = samples.stepped_block()
    Vn, F = samples.gaussian_noise(V, F, 0.6, seed=3), F.astype(np.int32)
    r = mf.denoise(Vn, F)
    assert r.noise_estimate >= 0.2 and r.max_iterations_used == 300.0
    assert "max_iterations=300" in r.auto_parameters.split()
    assert r.iterations == 300 or r.converged
    old = mf.denoise(Vn, F, max_iterations=100)
    assert old.iterations <= 100 and old.max_iterations_used == 100.0
    assert "max_iterations" not in _chosen(old.auto_parameters)
    assert not np.array_equal(old.V, r.V)


def test_explicit_values_win_and_old_defaults_are_reached_by_naming(noisy):
    Vn, F = noisy
    r = mf.denoise(Vn, F, alpha=7.0)
    assert "alpha" not in _chosen(r.auto_parameters) and "r_p" in _chosen(r.auto_parameters)
    assert r.alpha_used == 7.0 and r.r_p_used == float(_chosen(r.auto_parameters)["r_p"])
    named = {"alpha": 10.0, "r_p": 3.0, "dynamic_weights": True, "max_iterations": 100, "unfold_normals": False}
    old = mf.denoise(Vn, F, **named)
    assert old.auto_parameters in ("", None)  # every automatic parameter given
    ref = _params.run(WHO, Vn, F, named)
    np.testing.assert_array_equal(old.V, ref["V"])
    assert not np.array_equal(old.V, mf.denoise(Vn, F).V)  # the automatic choice differs here
    # Named as None means automatic, as when left out.
    np.testing.assert_array_equal(mf.denoise(Vn, F, alpha=None).V, mf.denoise(Vn, F).V)


def test_the_cli_chooses_the_same(noisy, tmp_path):
    from meshfilters.mesh_files import save_mesh

    Vn, F = noisy
    save_mesh(str(tmp_path / "in.ply"), Vn, F)
    cli = [sys.executable, "-P", "-m", "meshfilters.cli"]
    out = json.loads(subprocess.run(cli + ["denoise", str(tmp_path / "in.ply"), str(tmp_path / "out.ply"), "--json"],
                                    capture_output=True, text=True, check=True).stdout)
    r = mf.denoise(Vn, F)
    assert out["auto_parameters"] == r.auto_parameters
    assert out["noise_estimate"] == pytest.approx(r.noise_estimate, rel=1e-12)
    given = json.loads(subprocess.run(cli + ["denoise", str(tmp_path / "in.ply"), str(tmp_path / "o2.ply"), "--alpha",
                                             "7", "--json"], capture_output=True, text=True, check=True).stdout)
    assert "alpha" not in _chosen(given["auto_parameters"])
    est = json.loads(subprocess.run(cli + ["estimate-noise", str(tmp_path / "in.ply"), "--json"],
                                    capture_output=True, text=True, check=True).stdout)
    assert est == pytest.approx(mf.estimate_noise(Vn, F))


def test_pymeshlab_chooses_the_same(noisy):
    pymeshlab = pytest.importorskip("pymeshlab")
    if pymeshlab_plugin.plugin_path() is None:
        if IN_CI:
            pytest.fail("the MeshLab plugin was not built")
        pytest.skip("the MeshLab plugin was not built (no MeshLab SDK at build time)")
    assert pymeshlab_plugin.load(fallback=False) == "plugin"
    Vn, F = noisy
    r = mf.denoise(Vn, F)
    for run in (lambda ms: ms.apply_coord_high_order_normal_denoising(),
                lambda ms: pymeshlab_plugin.fallback(WHO)(ms)):
        ms = pymeshlab.MeshSet()
        ms.add_mesh(pymeshlab.Mesh(Vn, F), "noisy")
        info = run(ms)
        # pymeshlab keeps only the numbers of the plugin's result dict (auto_parameters is text):
        # the choice reaches it as <name>_used
        assert info.get("auto_parameters", r.auto_parameters) == r.auto_parameters
        assert info["noise_estimate"] == pytest.approx(r.noise_estimate, rel=1e-12)
        chosen = _chosen(r.auto_parameters)
        assert {k: info[f"{k}_used"] for k in chosen} == pytest.approx({k: float(v) for k, v in chosen.items()},
                                                                        rel=1e-3)
        np.testing.assert_array_equal(ms.current_mesh().vertex_matrix(), r.V)
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(Vn, F), "noisy")
    assert ms.compute_noise_estimate() == pytest.approx(mf.estimate_noise(Vn, F))
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(Vn, F), "noisy")
    ms.apply_coord_high_order_normal_denoising(alpha=7.0)
    np.testing.assert_array_equal(ms.current_mesh().vertex_matrix(), mf.denoise(Vn, F, alpha=7.0).V)
