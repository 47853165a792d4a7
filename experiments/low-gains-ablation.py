#!/usr/bin/env python3
"""The low-gain ablations read side by side (docs/fidelity.md).

For each choice of experiments/study-low-gains.toml (the earlier sensing reading, at c71b80d, with
one open choice changed), from the committed studies results/studies/low-gains.csv (eta tuned) and
low-gains-paper-eta.csv (the paper's eta x c) and their claims CSVs:
  - A's and B's E_p low/high ratio (medians over seeds) at the paper's eta x c and tuned, against
    the paper's 14.3 and 23.8;
  - the tuned eta's low/high ratio, and the stability edge's: the largest eta at which a run of the
    study's length does not diverge, bisected here to 0.01 decade over 3 seeds (the tuner's own edge
    is the first diverged point of a coarse grid, up to 0.8 decades above the optimum at high gains);
    the paper's own eta rises 45x (A) and 22.5x (B);
  - claims 4 and 5 (PASS / judged over the seeds), tuned and at the paper's eta;
  - the distance to the paper (median |log10(ours/paper)|, medians over seeds first): Table 1's
    network cells (every measure), the held-out network rows of Tables 2-3, and the low-gain E_v of
    feedforward and uncompensated.
Writes OUT/low-gains-ablation.md and OUT/low-gains-edges.csv (committed: results/fidelity).

Usage: PYTHONPATH=build/release/python /usr/bin/python3 experiments/low-gains-ablation.py
           [--jobs N] [--seeds S] [--studies DIR] [--edges-from CSV] OUT
--studies reads the study CSVs from DIR (default results/studies); --edges-from reuses an edges
CSV instead of bisecting again (no rct module needed: how CI checks the committed table).
Standard library only, apart from the rct module for the bisection."""
import argparse
import csv
import math
import statistics
import sys
import tomllib
from pathlib import Path

SRC = Path(__file__).resolve().parent.parent
# The keys of the network schemes' scope (config/network_rows.cpp): they cannot change an
# uncompensated run, whose rows the sweep keeps once for every choice that differs only in them.
NETWORK_KEYS_PREFIX = ("learning.", "network.")


def number_or_text(v):
    """A cell as the study wrote it: a number, a per-joint list of one number, or a word."""
    parts = str(v).split(",")
    try:
        nums = [float(p) for p in parts]
    except ValueError:
        return str(v)
    return nums[0] if len(set(nums)) == 1 else tuple(nums)


def choices(study):
    """The study's [base] and its choices: a list of (label, {key: value})."""
    spec = tomllib.loads(study.read_text())
    zip_ = next(z for z in spec["zip"] if "sensing.acceleration" in z)
    keys = list(zip_)
    n = len(zip_[keys[0]])
    rows = [{k: zip_[k][i] for k in keys} for i in range(n)]
    mode = {k: statistics.mode(r[k] for r in rows) for k in keys}
    out = []
    for r in rows:
        moved = [f"{k} = {r[k]}" for k in keys if r[k] != mode[k]]
        out.append(("the reading" if not moved else "; ".join(moved), r))
    return spec["base"], out


def matches(row, choice):
    """Whether a study row ran under a choice (a scheme without network: its keys only)."""
    for k, v in choice.items():
        if row["scheme"] == "uncompensated" and k.startswith(NETWORK_KEYS_PREFIX):
            continue
        if number_or_text(row[k]) != number_or_text(v):
            return False
    return True


def cell_values(rows, choice, gains, scheme, signal, measure):
    vals = []
    for r in rows:
        if r["gains.set"] != gains or r["scheme"] != scheme or not matches(r, choice):
            continue
        if scheme != "uncompensated" and r["signal"] != signal:
            continue
        vals.append(float(r[measure]) if r["status"] == "ok" else math.inf)
    return vals


def median(vals):
    return statistics.median(vals) if vals else math.nan


def paper_values():
    """(gains, scheme, signal) -> the paper's E_p, E_v, E_c and eta (Tables 1-2's rows)."""
    out = {}
    for r in csv.DictReader(open(SRC / "experiments" / "paper_tables.csv")):
        key = (r["gains"], r["scheme"], r["signal"] if r["scheme"] != "uncompensated" else "")
        if key in out:  # Table 3 repeats B/v
            continue
        out[key] = {"Ep": float(r["Ep_rad"]), "Ev": float(r["Ev_rad_s"]), "Ec": float(r["Ec_m"]),
                    "eta": float(r["eta"]) if r["eta"] else math.nan}
    return out


def ratio(low, high):
    """low / high, or inf where the low-gain cell diverged and NaN where the high-gain one did."""
    if math.isinf(high) or math.isnan(high) or math.isnan(low):
        return math.nan
    return low / high


NETWORK_ROWS = [("high", s, "v") for s in ("A", "B", "C", "feedforward")] + [
    ("high", "B", "vPD"), ("high", "B", "vP")] + [("low", s, "v") for s in ("A", "B", "C", "feedforward")] + [
    ("low", "B", "vPD"), ("low", "B", "vP")]


def distance(rows, choice, cell, measure, paper):
    ours = median(cell_values(rows, choice, *cell, measure))
    if not ours > 0 or math.isinf(ours):
        return math.inf
    return abs(math.log10(ours / paper[(cell[0], cell[1], cell[2] if cell[1] != "uncompensated" else "")][measure]))


def claims(path, choice, keys):
    """{claim: "passed/judged"} of the condition matching the choice in a claims CSV."""
    out = {}
    for r in csv.DictReader(open(path)):
        if all(number_or_text(r[k]) == number_or_text(choice[k]) for k in keys if k in r):
            out[int(r["claim"])] = f"{r['passed']}/{r['judged']}"
    return out


def bisect_edges(base, chs, seeds, jobs, cycles):
    """The largest eta (log10 in [-7, -1], to 0.006 decade) whose run does not diverge, per
    choice, scheme (A, B), gain set and seed."""
    import rct

    fixed = {k: v for k, v in base.items() if k != "learning.eta"}
    jobs_ = []
    for ci, (_, ch) in enumerate(chs):
        for scheme in ("A", "B"):
            for gains in ("high", "low"):
                for seed in range(1, seeds + 1):
                    p = dict(fixed, **ch)
                    p.update({"scheme": scheme, "signal": "v", "gains.set": gains, "network.seed": seed,
                              "sim.cycles": cycles, "sim.measure_cycle": cycles})
                    jobs_.append(((ci, scheme, gains, seed), p))

    def diverges(points):
        runs = [dict(p, **{"learning.eta": 10.0 ** x}) for (_, p), x in points]
        return [r.status != "ok" for r in rct.run_many(runs, jobs=jobs)]

    lo = [-7.0] * len(jobs_)
    hi = [-1.0] * len(jobs_)
    top = diverges(list(zip(jobs_, hi)))
    for _ in range(10):
        mids = [(a + b) / 2 for a, b in zip(lo, hi)]
        d = diverges(list(zip(jobs_, mids)))
        for i, m in enumerate(mids):
            if d[i]:
                hi[i] = m
            else:
                lo[i] = m
    return [(key, 10.0 ** lo[i] if top[i] else math.inf) for i, (key, _) in enumerate(jobs_)]


def fmt(x, digits=3):
    if isinstance(x, str):
        return x
    if math.isnan(x):
        return "—"
    if math.isinf(x):
        return "∞"
    return f"{x:.{digits}g}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--studies", default=str(SRC / "results" / "studies"))
    ap.add_argument("--edges-from")
    a = ap.parse_args()
    study = SRC / "experiments" / "study-low-gains.toml"
    base, chs = choices(study)
    res = Path(a.studies)
    tuned = list(csv.DictReader(open(res / "low-gains.csv")))
    at_paper = list(csv.DictReader(open(res / "low-gains-paper-eta.csv")))
    keys = list(chs[0][1])
    paper = paper_values()
    paper_ratio = {s: paper[("low", s, "v")]["Ep"] / paper[("high", s, "v")]["Ep"] for s in "AB"}
    paper_eta_ratio = {s: paper[("low", s, "v")]["eta"] / paper[("high", s, "v")]["eta"] for s in "AB"}
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)

    if a.edges_from:
        edges = [((int(r["choice"]), r["scheme"], r["gains"], int(r["seed"])), float(r["edge_eta"]))
                 for r in csv.DictReader(open(a.edges_from))]
    else:
        edges = bisect_edges(base, chs, a.seeds, a.jobs, int(base["sim.cycles"]))
        with open(out / "low-gains-edges.csv", "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["choice", "label", "scheme", "gains", "seed", "edge_eta"])
            for (ci, s, g, seed), e in edges:
                w.writerow([ci, chs[ci][0], s, g, seed, repr(e)])
    edge = {}
    for (ci, s, g, _), e in edges:
        edge.setdefault((ci, s, g), []).append(e)
    seeds = max(seed for (_, _, _, seed), _ in edges)

    lines = ["# The low-gain ablations side by side", "",
             "Written by `experiments/low-gains-ablation.py` from `results/studies/low-gains.csv` (η "
             "tuned), `low-gains-paper-eta.csv` (the paper's η × 0.0782) and their `-claims.csv`, and the "
             "stability edges it bisects (`low-gains-edges.csv`: the largest η whose two-cycle run does "
             f"not diverge, to 0.01 decade, median over seeds 1–{seeds}). Each row is the earlier "
             "sensing reading (c71b80d) with one choice changed (experiments/study-low-gains.toml). Paper: A's E_p "
             f"low/high {paper_ratio['A']:.1f}, B's {paper_ratio['B']:.1f}; its η rises "
             f"{paper_eta_ratio['A']:.0f}× (A) and {paper_eta_ratio['B']:.1f}× (B). A ratio reads "
             "∞ where the low-gain cell diverged in most seeds, — where the high-gain one did.", "",
             "## E_p low/high and the η that learning at low gains can take", "",
             "| # | choice | A E_p low/high, paper η | B, paper η | A, tuned | B, tuned | A tuned η low/high | B | A edge low/high | B | A edge high, low | B edge high, low |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    rows_md = []
    for ci, (label, ch) in enumerate(chs):
        r = [str(ci), label]
        for src in (at_paper, tuned):
            for s in ("A", "B"):
                hi_ = median(cell_values(src, ch, "high", s, "v", "Ep"))
                lo_ = median(cell_values(src, ch, "low", s, "v", "Ep"))
                r.append(fmt(ratio(lo_, hi_)))
        for s in ("A", "B"):
            # A diverged run's tuned eta is no eta: only the runs that kept their tuned gain count.
            hi_ = median([e for e, p in zip(cell_values(tuned, ch, "high", s, "v", "learning.eta"),
                                            cell_values(tuned, ch, "high", s, "v", "Ep"))
                          if not math.isinf(p)] or [math.inf])
            lo_ = median([e for e, p in zip(cell_values(tuned, ch, "low", s, "v", "learning.eta"),
                                            cell_values(tuned, ch, "low", s, "v", "Ep"))
                          if not math.isinf(p)] or [math.inf])
            r.append(fmt(ratio(lo_, hi_)))
        for s in ("A", "B"):
            eh, el = median(edge.get((ci, s, "high"), [])), median(edge.get((ci, s, "low"), []))
            r.append(fmt(ratio(el, eh)))
        for s in ("A", "B"):
            eh, el = median(edge.get((ci, s, "high"), [])), median(edge.get((ci, s, "low"), []))
            r.append(fmt(eh) + ", " + fmt(el))
        rows_md.append("| " + " | ".join(r) + " |")
    lines += rows_md
    lines += ["", "## Claims 4 and 5, and the distance to the paper", "",
              "Claims as PASS / judged over the seeds (`-claims.csv`). Distances: median "
              "|log10(ours / paper)| of the cells' medians over seeds, at the paper's η × c (∞: a "
              "cell diverged in most seeds); Table 1: its four network rows, all three measures; "
              "held out: the eight network rows of Tables 2–3 apart from Table 1's, all three "
              "measures; then the E_v cells (signed, log10 ours/paper) of A and B at both gain sets "
              "and of feedforward and the uncompensated controller at low gains.", "",
              "| # | choice | claim 4 tuned | claim 4 paper η | claim 5 tuned | claim 5 paper η | Table 1 | held out | diverged held-out rows | A E_v high, low | B E_v high, low | feedforward low E_v | uncompensated low E_v |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for ci, (label, ch) in enumerate(chs):
        ct = claims(res / "low-gains-claims.csv", ch, keys)
        cp = claims(res / "low-gains-paper-eta-claims.csv", ch, keys)
        t1 = [distance(at_paper, ch, c, m, paper) for c in NETWORK_ROWS if c[0] == "high"
              and c[2] == "v" for m in ("Ep", "Ev", "Ec")]
        held = [c for c in NETWORK_ROWS if not (c[0] == "high" and c[2] == "v")]
        ho = [distance(at_paper, ch, c, m, paper) for c in held for m in ("Ep", "Ev", "Ec")]
        diverged = sum(1 for c in held if math.isinf(median(cell_values(at_paper, ch, *c, "Ep"))))

        def signed(scheme, gains="low"):
            v = median(cell_values(at_paper, ch, gains, scheme, "v", "Ev"))
            p = paper[(gains, scheme, "v" if scheme != "uncompensated" else "")]["Ev"]
            return math.log10(v / p) if v > 0 and not math.isinf(v) else math.inf
        lines.append("| " + " | ".join([str(ci), label, ct.get(4, "—"), cp.get(4, "—"), ct.get(5, "—"),
                                         cp.get(5, "—"), fmt(median(t1), 2), fmt(median(ho), 2), str(diverged),
                                         f"{signed('A', 'high'):+.2f}, {signed('A'):+.2f}",
                                         f"{signed('B', 'high'):+.2f}, {signed('B'):+.2f}",
                                         f"{signed('feedforward'):+.2f}", f"{signed('uncompensated'):+.2f}"]) + " |")
    (out / "low-gains-ablation.md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out / 'low-gains-ablation.md'}")


if __name__ == "__main__":
    sys.exit(main())
