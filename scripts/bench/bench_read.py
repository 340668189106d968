"""Reading speed of meshfilters.mesh_files against pymeshlab's own loader on the Stanford
dragon (437,645 vertices, 871,414 faces), written by pymeshlab as OBJ, PLY (binary, ascii),
OFF and STL, and by meshfilters as OBJ ("obj-meshfilters": 9 significant digits, the data
being float32, no normals or colours). Median of --repeat alternating runs; a Markdown table.

    nice -n 5 python scripts/bench/bench_read.py --out docs/benchmarks_read.md
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
DATA = REPO.parent / "shared" / "data"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--formats", nargs="+", default=["obj", "obj-meshfilters", "ply", "ply-ascii", "off", "stl"])
    ap.add_argument("--out", type=Path)
    args = ap.parse_args(argv)
    import pymeshlab

    from meshfilters.mesh_files import load_mesh, save_mesh

    from common import data_loader

    load = data_loader(DATA)  # the data set's own loader

    V, F = load.load("stanford-dragon")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for fmt in args.formats:
            ext = fmt.split("-")[0]
            path = os.path.join(tmp, f"dragon-{fmt}.{ext}")
            if fmt == "obj-meshfilters":
                save_mesh(path, V, F, precision="float")
            else:
                ms = pymeshlab.MeshSet()
                ms.add_mesh(pymeshlab.Mesh(V, F.astype(np.int32)))
                opts = {"binary": fmt != "ply-ascii"} if ext in ("ply", "stl") else {}
                ms.save_current_mesh(path, **opts)
            ours, theirs = [], []
            for _ in range(args.repeat):
                t = time.perf_counter()
                m = load_mesh(path)
                ours.append(time.perf_counter() - t)
                t = time.perf_counter()
                ms2 = pymeshlab.MeshSet()
                ms2.load_new_mesh(path)
                c = ms2.current_mesh()
                Vp, Fp = c.vertex_matrix(), c.face_matrix()
                theirs.append(time.perf_counter() - t)
            same = m.n_faces == len(Fp) and m.n_vertices == len(Vp)
            a, b = statistics.median(ours), statistics.median(theirs)
            rows.append((fmt, os.path.getsize(path) / 1e6, a, b, a / b, same))
            print(f"{fmt}: ours {a:.3f} s, pymeshlab {b:.3f} s", file=sys.stderr)
    load_avg = os.getloadavg()[0]
    lines = ["# Reading speed", "",
             "`scripts/bench/bench_read.py`: `meshfilters.mesh_files.load_mesh` (strict readers) against "
             "pymeshlab's `load_new_mesh` plus `vertex_matrix()`/`face_matrix()`, on the Stanford dragon "
             f"(437,645 vertices, 871,414 faces) written by pymeshlab; median of {args.repeat} alternating runs. "
             f"The machine (2 cores) was shared with other jobs (load average {load_avg:.1f}): the times are "
             "indicative, the ratio less so than on an idle machine.", "",
             "| file | MB | meshfilters s | pymeshlab s | ratio | same counts |", "|---|---:|---:|---:|---:|---|"]
    lines += [f"| {f} | {mb:.1f} | {a:.3f} | {b:.3f} | {r:.2f} | {'yes' if s else 'no'} |" for f, mb, a, b, r, s in rows]
    lines += ["", "    python scripts/bench/bench_read.py --repeat 3 --out docs/benchmarks_read.md", "",
              "pymeshlab writes OBJ and OFF with vertex normals and colours and 16-17 significant digits "
              "(3 times the numbers of the meshfilters OBJ). The text readers find lines, keywords and "
              "indices with numpy and convert the numbers in the core (`std::from_chars`, correctly "
              "rounded like numpy's own conversion, which it replaced: that was 2.0x pymeshlab on the OBJ). "
              "STL (binary): both readers merge the corners STL repeats; meshfilters keeps the dragon's "
              "zero-area triangles (corners equal after float32 rounding) with corners of their own, so its "
              "vertex count is higher by 2 per such triangle (`same counts`: no) and the merge by sorting "
              "costs the time."]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        args.out.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
