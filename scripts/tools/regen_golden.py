#!/usr/bin/env python3
"""Regenerates tests/golden/*.ply from tests/support/golden_cases.py and says what changed.

    python scripts/tools/regen_golden.py          # rewrite, then review `git diff --stat tests/golden`
    python scripts/tools/regen_golden.py --dry    # only report what would change

For each case it prints the mesh-diff of the old golden against the new output (the metrics
that moved), so a reviewer sees the change before accepting it.
"""
from __future__ import annotations

import argparse
import sys

import _support  # noqa: E402  (beside this script)

_support.support()
from support import golden_cases  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dry", action="store_true", help="report only, write nothing")
    ap.add_argument("cases", nargs="*", help="only these case names")
    args = ap.parse_args()
    from meshfilters.diff import diff_meshes

    golden_cases.GOLDEN.mkdir(parents=True, exist_ok=True)
    changed = 0
    for case in golden_cases.CASES:
        if args.cases and case.name not in args.cases:
            continue
        if not case.input_path.exists():
            print(f"{case.name}: input {case.input_path} missing, skipped")
            continue
        out = golden_cases.run_numpy(case)
        old = case.golden_path
        if not old.exists():
            print(f"{case.name}: new")
            same = False
        elif case.output == "mesh":
            report = diff_meshes(old, out, {"vertex_displacement": 0.0})
            same = report.ok
            print(f"{case.name}: {'unchanged' if same else 'CHANGED'}")
            if not same:
                print(report.to_table())
        else:
            try:
                golden_cases.compare(case, out)
                same = True
                print(f"{case.name}: unchanged")
            except AssertionError as e:
                same = False
                print(f"{case.name}: CHANGED\n{e}")
        changed += not same
        if not same and not args.dry:  # an unchanged golden keeps its bytes (and its writer's header)
            golden_cases.save(case, out)
    print(f"{changed} case(s) new or changed" + (" (dry run)" if args.dry else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
