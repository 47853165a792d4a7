#!/usr/bin/env python3
"""Checks that a regenerated results folder matches the committed one.

    scripts/check-results.py COMMITTED REGENERATED [--not-regenerated NAME ...] [--other DIR ...]

Every file under REGENERATED must exist under COMMITTED and hold the same results:
  - CSV: the same header and rows, each cell equal as text or, where both parse as numbers, equal
    as numbers (NaN equals NaN);
  - JSON (run.json): equal after parsing, with the run's wall time ("wall_s") and the commit it was
    built from ("git_commit", "git_dirty") masked, since those change with every run;
  - anything else (Markdown): equal byte for byte.
Every file under COMMITTED that the regeneration did not write is an error too (a result the code
no longer produces), except the paths given with --not-regenerated (files other commands write)
and the folders given with --other (other experiments' results, checked on their own).
Figures (a "figures" folder, any .png) are never compared: they are drawn by matplotlib, not
computed by rct.

Exit status 0 when everything matches, 1 with one line per difference otherwise.
"""
import argparse
import csv
import io
import json
import math
import sys
from pathlib import Path

MASKED_JSON_KEYS = {"wall_s", "git_commit", "git_dirty"}
MAX_REPORTED = 5  # differences listed per file


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def cells_equal(a, b):
    if a == b:
        return True
    x, y = number(a), number(b)
    if x is None or y is None:
        return False
    return x == y or (math.isnan(x) and math.isnan(y))


def compare_csv(committed, regenerated, name):
    old = list(csv.reader(io.StringIO(committed.read_text())))
    new = list(csv.reader(io.StringIO(regenerated.read_text())))
    diffs = []
    if len(old) != len(new):
        diffs.append(f"{name}: {len(new)} lines regenerated, {len(old)} committed")
    for i, (ro, rn) in enumerate(zip(old, new)):
        if len(ro) != len(rn):
            diffs.append(f"{name}:{i + 1}: {len(rn)} cells regenerated, {len(ro)} committed")
            continue
        header = old[0] if old else []
        for j, (a, b) in enumerate(zip(ro, rn)):
            if not cells_equal(a, b):
                col = header[j] if j < len(header) else str(j + 1)
                diffs.append(f"{name}:{i + 1}: column {col}: regenerated {b!r}, committed {a!r}")
    return diffs


def masked(value):
    if isinstance(value, dict):
        return {k: ("<masked>" if k in MASKED_JSON_KEYS else masked(v)) for k, v in value.items()}
    if isinstance(value, list):
        return [masked(v) for v in value]
    return value


def json_diffs(a, b, path, out):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                out.append(f"{path}/{k}: only {'regenerated' if k in b else 'committed'}")
            else:
                json_diffs(a[k], b[k], f"{path}/{k}", out)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{path}: {len(b)} entries regenerated, {len(a)} committed")
        for i, (x, y) in enumerate(zip(a, b)):
            json_diffs(x, y, f"{path}[{i}]", out)
    elif a != b and not (isinstance(a, float) and isinstance(b, float)
                         and math.isnan(a) and math.isnan(b)):
        out.append(f"{path}: regenerated {b!r}, committed {a!r}")


def compare_json(committed, regenerated, name):
    out = []
    json_diffs(masked(json.loads(committed.read_text())),
               masked(json.loads(regenerated.read_text())), name, out)
    return out


def compare_text(committed, regenerated, name):
    old, new = committed.read_bytes(), regenerated.read_bytes()
    if old == new:
        return []
    ol, nl = old.decode(errors="replace").splitlines(), new.decode(errors="replace").splitlines()
    for i, (a, b) in enumerate(zip(ol, nl)):
        if a != b:
            return [f"{name}:{i + 1}: regenerated {b!r}, committed {a!r}"]
    return [f"{name}: {len(nl)} lines regenerated, {len(ol)} committed"]


def is_figure(rel):
    return "figures" in rel.parts or rel.suffix == ".png"


def compare(committed_root, regenerated_root, not_regenerated, others):
    diffs = []
    for new in sorted(regenerated_root.rglob("*")):
        rel = new.relative_to(regenerated_root)
        if new.is_dir() or is_figure(rel):
            continue
        old = committed_root / rel
        name = str(committed_root / rel)
        if not old.exists():
            diffs.append(f"{name}: regenerated but not committed")
            continue
        compare_one = {".csv": compare_csv, ".json": compare_json}.get(new.suffix, compare_text)
        found = compare_one(old, new, name)
        diffs += found[:MAX_REPORTED]
        if len(found) > MAX_REPORTED:
            diffs.append(f"{name}: {len(found) - MAX_REPORTED} more differences")
    for old in sorted(committed_root.rglob("*")):
        rel = old.relative_to(committed_root)
        if old.is_dir() or is_figure(rel) or str(rel) in not_regenerated:
            continue
        if len(rel.parts) > 1 and rel.parts[0] in others:
            continue  # another experiment's folder
        if not (regenerated_root / rel).exists():
            diffs.append(f"{committed_root / rel}: committed but no longer produced")
    return diffs


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("committed", type=Path)
    p.add_argument("regenerated", type=Path)
    p.add_argument("--not-regenerated", action="append", default=[], metavar="PATH",
                   help="a file under COMMITTED (relative path) that another command writes")
    p.add_argument("--other", action="append", default=[], metavar="DIR",
                   help="a folder directly in COMMITTED holding another experiment's results")
    a = p.parse_args()
    for d in (a.committed, a.regenerated):
        if not d.is_dir():
            sys.exit(f"check-results: {d}: not a folder")
    diffs = compare(a.committed, a.regenerated, set(a.not_regenerated), set(a.other))
    for d in diffs:
        print(d)
    if diffs:
        print(f"check-results: {a.regenerated} does not match {a.committed} "
              f"({len(diffs)} differences)", file=sys.stderr)
        return 1
    files = sum(1 for f in a.regenerated.rglob("*") if f.is_file())
    print(f"check-results: {a.committed} matches its regeneration ({files} files)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
