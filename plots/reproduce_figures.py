#!/usr/bin/env python3
"""Draws the paper's figures from an `rct reproduce` output directory.

    python3 plots/reproduce_figures.py results

reads results/timeseries/*.csv and results/table*.csv, writes results/figures/*.png:
  fig3_endpoint_high.png, fig5_endpoint_low.png    end-point path: uncompensated, Scheme A, reference
  fig4_joint_errors_high.png, fig6_joint_errors_low.png   joint errors: Scheme A vs feedforward
  ep_ours_vs_paper.png                               E_p per configuration, ours vs the paper (log)
  ep_per_scheme.png                                  the same without paper values (any experiment)
  error_vs_cycle.png                                 E_p and E_v of every cycle, for tables of > 2 cycles

Exit status 3 when matplotlib is missing (rct reports it as a warning), 1 on other errors.
"""

import csv
import math
import os
import statistics
import sys

from plotlib import PNG_META, pyplot, run

plt = pyplot()


def read_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        raise ValueError(path + ": no data rows")
    header, data = rows[0], rows[1:]
    # Time series written before the desired columns were renamed (qd_1 for q_des_1, xd for x_des).
    old = {"qd_": "q_des_", "qdotd_": "qdot_des_", "xd": "x_des", "yd": "y_des", "zd": "z_des"}
    for i, name in enumerate(header):
        for was, now in old.items():
            if name == was or (was.endswith("_") and name.startswith(was) and name[len(was):].isdigit()):
                header[i] = now + name[len(was):]
    return {name: [float(r[i]) for r in data] for i, name in enumerate(header)}


def series(directory, name):
    path = os.path.join(directory, "timeseries", name + ".csv")
    if not os.path.exists(path):
        return None
    return read_columns(path)


def endpoint_figure(directory, table, gains, number, out):
    unc = series(directory, "table%d_uncompensated" % table)
    a = series(directory, "table%d_A_v" % table)
    if unc is None or a is None:
        return None
    fig = plt.figure(figsize=(13, 4.6))
    panels = [
        ("(a) uncompensated", unc, "x", "y", "z", "tab:red"),
        ("(b) Scheme A", a, "x", "y", "z", "tab:blue"),
        ("(c) reference", a, "x_des", "y_des", "z_des", "black"),
    ]
    for k, (title, s, cx, cy, cz, colour) in enumerate(panels):
        ax = fig.add_subplot(1, 3, k + 1, projection="3d")
        if k < 2:
            ax.plot(a["x_des"], a["y_des"], a["z_des"], color="0.7", lw=0.8, ls="--", label="reference")
        ax.plot(s[cx], s[cy], s[cz], color=colour, lw=1.0, label=title.split(") ")[1])
        ax.set_title(title)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("z [m]")
        ax.legend(loc="upper left", fontsize=7)
    fig.suptitle(
        "Fig. %d: end point over two cycles (8 s), %s PD gains (wrist centre, base frame)"
        % (number, gains)
    )
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    fig.savefig(out, dpi=110, metadata=PNG_META)
    plt.close(fig)
    return out


def joint_error_figure(directory, table, gains, number, out):
    a = series(directory, "table%d_A_v" % table)
    ff = series(directory, "table%d_feedforward_v" % table)
    if a is None or ff is None:
        return None
    fig, axes = plt.subplots(3, 2, figsize=(11, 7), sharex=True)
    for j in range(3):
        for col, scale in enumerate(("linear", "log")):
            ax = axes[j][col]
            for s, name, colour in ((a, "Scheme A", "tab:blue"), (ff, "feedforward", "tab:orange")):
                e = [d - q for d, q in zip(s["q_des_%d" % (j + 1)], s["q_%d" % (j + 1)])]
                if scale == "log":
                    e = [abs(v) if v != 0 else float("nan") for v in e]
                ax.plot(s["t"], e, color=colour, lw=0.9, label=name)
            ax.set_yscale(scale)
            ax.set_ylabel("e%d [rad]" % (j + 1) if scale == "linear" else "|e%d| [rad]" % (j + 1))
            ax.grid(True, alpha=0.3)
            if j == 0:
                ax.legend(fontsize=8)
                ax.set_title("joint position error" + (" (log)" if scale == "log" else ""))
    for ax in axes[2]:
        ax.set_xlabel("t [s]")
    fig.suptitle("Fig. %d: joint position errors, %s PD gains: Scheme A and feedforward" % (number, gains))
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    fig.savefig(out, dpi=110, metadata=PNG_META)
    plt.close(fig)
    return out


def read_rows(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def measured_ep(row):
    return float(row["Ep"]) if row["status"] == "ok" else float("nan")


def table_numbers(directory):
    names = [n for n in os.listdir(directory) if n.startswith("table") and n.endswith(".csv")]
    return sorted(int(n[5:-4]) for n in names if n[5:-4].isdigit())


def ep_chart(directory, out, with_paper):
    tables = [(t, read_rows(os.path.join(directory, "table%d.csv" % t)))
              for t in table_numbers(directory)]
    tables = [(t, rows) for t, rows in tables if rows]
    has_paper = any(r["paper_Ep"] not in ("", "nan") for _, rows in tables for r in rows)
    if not tables or has_paper != with_paper:
        return None
    key = lambda r: (r["table"], r["gains"], r["scheme"], r["signal"])
    at_paper_eta = {key(r): r for r in read_rows(os.path.join(directory, "paper_eta.csv"))}
    fig, axes = plt.subplots(1, len(tables), figsize=(5.5 * len(tables), 5), squeeze=False)
    for ax, (t, rows) in zip(axes[0], tables):
        several_gains = len({r["gains"] for r in rows}) > 1
        several_signals = len({r["signal"] for r in rows if r["signal"]}) > 1
        labels, ours, ours_paper_eta, paper = [], [], [], []
        for r in rows:
            label = r["scheme"]
            if several_signals and r["signal"]:
                label += "/" + r["signal"]
            if several_gains:
                label += " (" + r["gains"] + ")"
            labels.append(label)
            ours.append(measured_ep(r))
            p = at_paper_eta.get(key(r))
            # Diverged at the paper's eta: no bar, and the label says so.
            if p is not None and p["status"] != "ok":
                labels[-1] += " *"
            ours_paper_eta.append(measured_ep(p) if p else float("nan"))
            paper.append(float(r["paper_Ep"]) if r["paper_Ep"] else float("nan"))
        x = list(range(len(rows)))
        if with_paper:
            w = 0.27
            ax.bar([i - w for i in x], ours, width=w, label="ours, eta tuned", color="tab:blue")
            ax.bar(x, ours_paper_eta, width=w, label="ours, paper's eta", color="tab:cyan")
            ax.bar([i + w for i in x], paper, width=w, label="paper", color="0.6")
        else:
            ax.bar(x, ours, width=0.6, label="learning gain tuned", color="tab:blue")
        ax.set_yscale("log")
        ax.set_xticks(x)
        ax.set_xticklabels(labels, rotation=40, ha="right", fontsize=8)
        ax.set_ylabel("E_p [rad] (second cycle)" if with_paper else "E_p [rad] (measured cycle)")
        ax.set_title("Table %d (%s gains)" % (t, " and ".join(sorted({r["gains"] for r in rows}))))
        ax.grid(True, axis="y", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("E_p per configuration, ours beside the paper (* diverged at the paper's eta)"
                 if with_paper else "E_p per configuration (learning gain tuned per row)")
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    fig.savefig(out, dpi=110, metadata=PNG_META)
    plt.close(fig)
    return out


def cycle_figure(directory, out):
    """E_p and E_v of every cycle; with seed_cycles.csv the median over seeds and their range."""
    seeded = os.path.exists(os.path.join(directory, "seed_cycles.csv"))
    rows = read_rows(os.path.join(directory, "seed_cycles.csv" if seeded else "cycles.csv"))
    curves = {}  # (table, gains) -> label -> cycle -> measure -> [values over seeds]
    for r in rows:
        label = r["scheme"] + ("/" + r["signal"] if r["signal"] else "")
        cycle = curves.setdefault((int(r["table"]), r["gains"]), {}).setdefault(label, {})
        for m in ("Ep", "Ev"):
            cycle.setdefault(int(r["cycle"]), {}).setdefault(m, []).append(float(r[m]))
    panels = sorted(k for k, v in curves.items() if max(c for l in v.values() for c in l) > 2)
    if not panels:
        return None
    fig, axes = plt.subplots(2, len(panels), figsize=(6 * len(panels), 8.6), squeeze=False)
    for col, key in enumerate(panels):
        for row, (m, unit) in enumerate((("Ep", "rad"), ("Ev", "rad/s"))):
            ax = axes[row][col]
            for label, cycles in sorted(curves[key].items()):
                xs = sorted(c for c in cycles if all(math.isfinite(v) for v in cycles[c][m]))
                if not xs:
                    continue
                mid = [statistics.median(cycles[c][m]) for c in xs]
                line, = ax.plot(xs, mid, marker="o", ms=2.5, label=label)
                if seeded and max(len(cycles[c][m]) for c in xs) > 1:
                    ax.fill_between(xs, [min(cycles[c][m]) for c in xs],
                                    [max(cycles[c][m]) for c in xs],
                                    color=line.get_color(), alpha=0.18, lw=0)
            ax.set_yscale("log")
            ax.set_xlabel("cycle")
            ax.set_ylabel("%s of the cycle [%s]" % ("E_p" if m == "Ep" else "E_v", unit))
            ax.set_title("Table %d (%s gains)" % key)
            ax.grid(True, alpha=0.3)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="center right", fontsize=8)
    fig.suptitle("Learning curves: E_p and E_v per cycle, learning gain tuned on the last cycle" +
                 (" (median over seeds, band: their range)" if seeded else ""))
    fig.tight_layout(rect=(0, 0, 0.86, 0.95))
    fig.savefig(out, dpi=110, metadata=PNG_META)
    plt.close(fig)
    return out


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print("usage: reproduce_figures.py RESULTS_DIR", file=sys.stderr)
        return 1 if len(argv) != 2 else 0
    directory = argv[1]
    figures = os.path.join(directory, "figures")
    os.makedirs(figures, exist_ok=True)
    made = [
        endpoint_figure(directory, 1, "high", 3, os.path.join(figures, "fig3_endpoint_high.png")),
        joint_error_figure(directory, 1, "high", 4, os.path.join(figures, "fig4_joint_errors_high.png")),
        endpoint_figure(directory, 2, "low", 5, os.path.join(figures, "fig5_endpoint_low.png")),
        joint_error_figure(directory, 2, "low", 6, os.path.join(figures, "fig6_joint_errors_low.png")),
        ep_chart(directory, os.path.join(figures, "ep_ours_vs_paper.png"), True),
        ep_chart(directory, os.path.join(figures, "ep_per_scheme.png"), False),
        cycle_figure(directory, os.path.join(figures, "error_vs_cycle.png")),
    ]
    made = [m for m in made if m]
    if not made:
        print("no time series or tables in " + directory, file=sys.stderr)
        return 1
    for m in made:
        print("wrote " + m)
    return 0


if __name__ == "__main__":
    run(main, "reproduce_figures.py")
