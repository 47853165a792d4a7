#!/usr/bin/env python3
"""The paper's readings side by side (docs/reproduction.md): for each reading's
`rct reproduce` output, the median |log10(ours / paper)| over every measure of its distinct
network rows, Table 1 apart from Tables 2-3, with diverged rows counted; Table 2's uncompensated
row per measure; and the claims' seed tallies from claims.md.

Usage: compare_readings.py OUT.md NAME=DIR [NAME=DIR ...]   (e.g. default=results)
Standard library only."""
import csv
import math
import re
import statistics
import sys
from pathlib import Path

MEASURES = ("Ep", "Ev", "Ec")


def rows_of(directory, paper_eta):
    if paper_eta:
        return list(csv.DictReader(open(directory / "paper_eta.csv")))
    rows = []
    for n in (1, 2, 3):
        f = directory / f"table{n}.csv"
        if f.exists():
            rows += csv.DictReader(open(f))
    return rows


def distance(row, m):
    if row["status"] != "ok" or not float(row[m]) > 0:
        return math.inf
    return abs(math.log10(float(row[m]) / float(row["paper_" + m])))


def pooled(directory, paper_eta):
    """(Table 1 median, its diverged rows, Tables 2-3 median, their diverged rows, row counts)."""
    seen, parts = set(), {True: ([], 0, 0), False: ([], 0, 0)}
    for r in rows_of(directory, paper_eta):
        if not r["signal"]:
            continue  # no network
        key = (r["gains"], r["scheme"], r["signal"])
        if key in seen:
            continue  # Table 3 repeats B/v of Tables 1-2
        seen.add(key)
        cells, diverged, count = parts[r["table"] == "1"]
        cells += [distance(r, m) for m in MEASURES]
        parts[r["table"] == "1"] = (cells, diverged + (r["status"] != "ok"), count + 1)
    return parts


def text(v):
    return "diverged" if math.isinf(v) else f"{v:.2f}"


def unc_low(directory):
    for r in rows_of(directory, False):
        if r["table"] == "2" and r["scheme"] == "uncompensated":
            return " / ".join(text(distance(r, m)) for m in MEASURES)
    return "—"


def tallies(directory):
    md = (directory / "claims.md").read_text()
    found = re.findall(r"^\| (\d)\. .*? \| PASS (\d+)/(\d+) \| PASS (\d+)/(\d+) \|$", md, re.M)
    return {int(c): f"{a}/{n} · {b}/{n}" for c, a, n, b, _ in found}


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out = Path(sys.argv[1])
    readings = [(a.split("=", 1)[0], Path(a.split("=", 1)[1])) for a in sys.argv[2:]]
    lines = [
        "# The readings side by side",
        "",
        "Written by `plots/compare_readings.py` from each reading's `rct reproduce` output. Median "
        "|log10(ours / paper)| over every measure (E_p, E_v, E_c) of the distinct network rows "
        "(Table 3's B/v counted once with Tables 1-2), a diverged row counting as infinitely far; "
        "which cells a reading fitted is in its own tables.md.",
        "",
        "| | " + " | ".join(f"{n} (`{d}`)" for n, d in readings) + " |",
        "|---|" + "---|" * len(readings),
    ]
    for paper_eta, label in ((True, "at the paper's η (× paper_eta_scale)"), (False, "η tuned")):
        for table1, rows in ((True, "Table 1's network rows"), (False, "Tables 2–3's network rows")):
            cells = []
            for _, d in readings:
                values, diverged, count = pooled(d, paper_eta)[table1]
                cells.append(f"{text(statistics.median(values))} ({count} rows, {diverged} diverged)")
            lines.append(f"| {rows}, {label} | " + " | ".join(cells) + " |")
    lines.append("| Table 2's uncompensated row, E_p / E_v / E_c | "
                 + " | ".join(unc_low(d) for _, d in readings) + " |")
    t = [tallies(d) for _, d in readings]
    lines += ["", "Claims: PASS count over the network seeds, η tuned · at the paper's (scaled) η.", "",
              "| claim | " + " | ".join(n for n, _ in readings) + " |",
              "|---|" + "---|" * len(readings)]
    for c in range(1, 7):
        lines.append(f"| {c} | " + " | ".join(x.get(c, "—") for x in t) + " |")
    out.write_text("\n".join(lines) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
