#!/usr/bin/env python3
"""Draws the figures of an `rct calibrate` output directory.

    python3 plots/calibration_figures.py results/calibration/plant

reads DIR/profile.csv and DIR/cells.csv, writes
  DIR/profile.png   the profile of the objective along each free parameter (the others
                    re-optimised at every point): a flat curve is a choice the targets do not pin
                    down
  DIR/cells.png     log10(ours / target) of every cell before and after, fitted and held out

Exit status 3 when matplotlib is missing (rct reports it as a warning), 1 on other errors.
"""

import csv
import math
import os

from plotlib import PNG_META, pyplot, run

plt = pyplot()


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(path + ": no data rows")
    return rows


def profile_figure(directory):
    rows = read_rows(os.path.join(directory, "profile.csv"))
    names = []
    for r in rows:
        if r["parameter"] not in names:
            names.append(r["parameter"])
    cols = min(3, len(names))
    nrows = (len(names) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(4.2 * cols, 3.2 * nrows), squeeze=False)
    for k, name in enumerate(names):
        ax = axes[k // cols][k % cols]
        pts = [r for r in rows if r["parameter"] == name]
        numeric = True
        try:
            xs = [float(r["value"]) for r in pts]
        except ValueError:
            numeric = False
        ys = [float(r["objective"]) for r in pts]
        if numeric:
            ax.plot(xs, ys, "o-", color="tab:blue")
            if min(xs) > 0 and max(xs) / min(xs) > 20:
                ax.set_xscale("log")
        else:
            xs = list(range(len(pts)))
            ax.plot(xs, ys, "o", color="tab:blue")
            ax.set_xticks(xs)
            ax.set_xticklabels([r["value"] for r in pts], rotation=30)
        best = [(x, y) for x, y, r in zip(xs, ys, pts) if r["optimum"] == "1"]
        if best:
            ax.plot([best[0][0]], [best[0][1]], "*", color="tab:red", markersize=12)
        ident = pts[0]["identified"] == "1"
        ax.set_title(name + ("" if ident else "  (flat: not pinned down)"), fontsize=9)
        ax.set_ylabel("RMS log10(ours/target)")
        ax.grid(True, alpha=0.3)
    for k in range(len(names), nrows * cols):
        axes[k // cols][k % cols].axis("off")
    fig.suptitle("Profile along each free parameter, the others re-optimised (star: optimum)")
    fig.tight_layout()
    out = os.path.join(directory, "profile.png")
    fig.savefig(out, dpi=110, metadata=PNG_META)
    plt.close(fig)
    return out


def cells_figure(directory):
    rows = read_rows(os.path.join(directory, "cells.csv"))
    labels, before, after, colours = [], [], [], []

    def val(s):
        v = float(s)
        return 0.0 if math.isnan(v) else v

    for r in rows:
        row = "/".join(x for x in (r["table"], r["gains"], r["scheme"], r["signal"]) if x)
        labels.append(row + " " + r["measure"])
        before.append(val(r["log10_ratio_before"]))
        after.append(val(r["log10_ratio_after"]))
        colours.append("tab:red" if r["role"] == "fitted" else "tab:gray")
    fig, ax = plt.subplots(figsize=(max(6, 0.32 * len(rows)), 4.2))
    xs = range(len(rows))
    ax.bar([x - 0.2 for x in xs], before, width=0.4, color="white", edgecolor="black",
           label="before")
    ax.bar([x + 0.2 for x in xs], after, width=0.4, color=colours, label="after")
    ax.axhline(0, color="black", linewidth=0.8)
    ax.set_xticks(list(xs))
    ax.set_xticklabels(labels, rotation=90, fontsize=7)
    ax.set_ylabel("log10(ours / target)")
    ax.set_title("Cells before and after (red: fitted, grey: held out; 0 = diverged)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    out = os.path.join(directory, "cells.png")
    fig.savefig(out, dpi=110, metadata=PNG_META)
    plt.close(fig)
    return out


def main(argv):
    if len(argv) != 2:
        raise ValueError("usage: calibration_figures.py DIR")
    for out in (profile_figure(argv[1]), cells_figure(argv[1])):
        print("wrote " + out)
    return 0


if __name__ == "__main__":
    run(main, "calibration_figures.py")
