"""The golden-mesh cases: every filter on generated samples and on a real scan.

One list used by tests/test_golden.py (compares, through the numpy path and through pymeshlab
with the plugin) and by scripts/tools/regen_golden.py (rewrites tests/golden/ and says what changed).
Tolerances live beside the goldens in tests/golden/meshdiff.toml.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
GOLDEN = REPO / "tests" / "golden"
SAMPLES = REPO / "samples"
DATA = REPO.parent / "shared" / "data"


@dataclass
class Case:
    name: str            # golden file: tests/golden/<name>.ply
    input: str           # samples/<input> or data:<name> (../shared/data/<name>.ply.gz)
    filter: str          # the pymeshlab filter name
    params: dict = field(default_factory=dict)
    reference: str = ""  # compute_denoising_error: the clean mesh, same notation as input

    @property
    def output(self) -> str:
        """What the filter gives, from its declared outputs: a mesh (.ply), face normals (.npy) or
        a result dict (.json)."""
        from meshfilters import _params

        f = _params.spec(self.filter)
        if f.outputs_in("face_normals"):
            return "normals"
        return "mesh" if f.outputs_in("vertices", "layer") else "dict"

    @property
    def input_path(self) -> Path:
        if self.input.startswith("data:"):
            return DATA / f"{self.input[5:]}.ply.gz"
        return SAMPLES / self.input

    @property
    def golden_path(self) -> Path:
        return GOLDEN / (self.name + {"mesh": ".ply", "normals": ".npy", "dict": ".json"}[self.output])

    @property
    def reference_path(self) -> Path:
        return Case("", self.reference, "").input_path



WHO_FIXED = {"alpha": 10.0, "r_p": 3.0, "dynamic_weights": True, "max_iterations": 100}
BILATERAL_FIXED = {"sigma_r": 0.35, "normal_iterations": 20}
CASES = [
    Case("torus_cloud_l0", "torus_cloud.ply", "generate_cut_pursuit_sparsification", {"alpha": 2.0}),
    Case("torus_cloud_nearest", "torus_cloud.ply", "generate_cut_pursuit_sparsification",
         {"alpha": 2.0, "representative": "nearest_input"}),
    Case("bunny_2000", "data:stanford-bunny", "generate_cut_pursuit_sparsification", {"target_points": 2000}),
    Case("torus_cloud_tv_l2", "torus_cloud.ply", "generate_cut_pursuit_sparsification",
         {"alpha": 2.0, "regularization": "tv", "reduced": "l2", "beta": 2.0}),
    Case("torus_cloud_l1_debias", "torus_cloud.ply", "generate_cut_pursuit_sparsification",
         {"alpha": 2.0, "regularization": "l1", "reduced": "l1", "beta": 2.0, "debias": True}),
    Case("torus_cloud_octree", "torus_cloud.ply", "generate_octree_sparsification", {"levels": 4}),
    # The denoisers name their old fixed defaults: their automatic values (auto_params.h) would
    # follow the rule as it is tuned, and the goldens pin the algorithms.
    Case("block_who", "block_noisy.ply", "apply_coord_high_order_normal_denoising", WHO_FIXED),
    Case("block_laplacian", "block_noisy.ply", "apply_coord_laplacian_normal_denoising", {"alpha": 10.0}),
    Case("torus_who", "torus_noisy.ply", "apply_coord_high_order_normal_denoising", WHO_FIXED),
    Case("torus_noise", "torus.ply", "apply_coord_gaussian_noise", {"noise": 0.3, "seed": 5}),
    Case("fandisk_who", "data:fandisk-noisy-0.3", "apply_coord_high_order_normal_denoising", WHO_FIXED),
    Case("block_normals", "block_noisy.ply", "apply_normal_high_order_filtering", WHO_FIXED),
    Case("block_error", "block_noisy.ply", "compute_denoising_error", reference="block.ply"),
    Case("block_tv", "block_noisy.ply", "apply_coord_tv_normal_denoising", {"alpha": 10.0, "r_p": 3.0}),
    Case("block_bilateral", "block_noisy.ply", "apply_coord_bilateral_normal_denoising", BILATERAL_FIXED),
    Case("block_bilateral_global", "block_noisy.ply", "apply_coord_bilateral_normal_denoising",
         {"scheme": "global", **BILATERAL_FIXED}),
    Case("block_l0", "block_noisy.ply", "apply_coord_l0_denoising", {"lambda_": 0.0}),
]


def run_numpy(case: Case):
    """(V, F) of the filter's output through the core's registry as the numpy API calls it (F
    None for clouds); the normals (#F by 3) or the result dict for the filters whose output is
    that. Which output is which comes from the filter's declaration."""
    from meshfilters import _params
    from meshfilters.mesh_files import load_mesh

    f = _params.spec(case.filter)
    m = load_mesh(case.input_path)
    F = None if m.F is None else np.ascontiguousarray(m.F, dtype=np.int32)
    meshes = {}
    if case.reference:
        ref = load_mesh(case.reference_path)
        meshes = {p.name: (ref.V, np.ascontiguousarray(ref.F, dtype=np.int32)) for p in f.params if p.type == "mesh"}
    r = _params.run(case.filter, m.V, F, case.params, meshes)
    if case.output == "normals":
        return r[f.outputs_in("face_normals")[0].name]
    if case.output == "dict":
        return f.summary(r)
    layer = f.outputs_in("layer")
    if layer:
        return r[layer[0].name], None
    return r[f.outputs_in("vertices")[0].name], m.F


def run_pymeshlab(case: Case):
    """As run_numpy, through pymeshlab (the plugin must be loaded)."""
    import pymeshlab

    from meshfilters.mesh_files import load_mesh

    m = load_mesh(case.input_path)
    ms = pymeshlab.MeshSet()
    if case.output == "dict":
        ref = load_mesh(case.reference_path)
        ms.add_mesh(pymeshlab.Mesh(ref.V, ref.F), "reference")
    ms.add_mesh(pymeshlab.Mesh(m.V) if m.F is None else pymeshlab.Mesh(m.V, m.F), "input")
    if case.output == "dict":  # the input is current (layer 1), the reference is layer 0
        return dict(ms.compute_denoising_error(reference_mesh=0, **case.params))
    getattr(ms, case.filter)(**case.params)
    if case.output == "normals":
        return ms.current_mesh().face_normal_matrix()
    out = ms.current_mesh()
    F = out.face_matrix()
    return out.vertex_matrix(), (F if len(F) else None)


def save(case: Case, out) -> None:
    """Writes a golden file for the output of run_numpy."""
    import json

    from meshfilters.mesh_files import save_mesh

    if case.output == "normals":
        np.save(case.golden_path, np.asarray(out))
    elif case.output == "dict":
        case.golden_path.write_text(json.dumps({k: out[k] for k in sorted(out)}, indent=1) + "\n")
    else:
        save_mesh(case.golden_path, *out)


def compare(case: Case, out) -> None:
    """Asserts the output equals the golden file (meshes with tests/golden/meshdiff.toml)."""
    import json

    if case.output == "normals":
        np.testing.assert_array_equal(np.asarray(out), np.load(case.golden_path))
        return
    if case.output == "dict":
        golden = json.loads(case.golden_path.read_text())
        assert {k: out[k] for k in sorted(out)} == golden
        return
    from meshfilters.cli_diff import tolerances_from_config
    from meshfilters.testing import assert_meshes_close

    defaults, tolerances = tolerances_from_config(GOLDEN / "meshdiff.toml", case.golden_path)
    assert_meshes_close(case.golden_path, out, defaults=defaults, **tolerances)
