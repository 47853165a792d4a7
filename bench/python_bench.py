#!/usr/bin/env python3
"""The Python module's two benchmark figures (docs/performance.md), not timed tests.

    PYTHONPATH=build/release/python python3 bench/python_bench.py [--cli build/release/rct]
        [--repeats 3] [--jobs 2]

1. Batch overhead: the same 100 C++ runs (schemes A, B, C, feedforward x 25 values of eta, two
   cycles each) by ``rct.run_many(runs, jobs=J)`` and by ``rct sweep FILE --jobs J`` (a process,
   its files and all); the median wall time of each over the repeats, and their ratio. The
   target is run_many within 5% of the command's time.
2. A Python compensator's cost per sample: a trivial one (learn and compensate return at once)
   and the numpy integral action of examples/compare.py, each against the C++ run of the same
   trajectory (the uncompensated loop, which the trivial one leaves as it is; the C++ pid scheme,
   which the integral action re-implements): the median wall time per sample over 5 runs. Compare
   within a pair: the uncompensated loop tracks worst, so its integrator takes the most steps.
"""

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import rct

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples"))
from compare import IntegralAction  # noqa: E402  (the integral action the docs quote)

SCHEMES = ["A", "B", "C", "feedforward"]
ETAS = [float(x) for x in np.logspace(-5, -3, 25)]


def batch_runs():
    return [{"scheme": s, "eta": e} for s in SCHEMES for e in ETAS]


def sweep_file(path):
    with open(path, "w") as f:
        f.write('[sweep]\ndescription = "python_bench: the batch run_many runs"\n[base]\n')
        f.write("[axes]\nscheme = [%s]\n" % ", ".join('"%s"' % s for s in SCHEMES))
        f.write('"learning.eta" = [%s]\n' % ", ".join(repr(e) for e in ETAS))


def time_cli(cli, sweep, jobs):
    out = tempfile.mkdtemp(prefix="rct-bench-sweep-")
    shutil.rmtree(out)
    start = time.perf_counter()
    subprocess.run([cli, "sweep", sweep, "--out", out, "--jobs", str(jobs), "--quiet"],
                   check=True, stdout=subprocess.DEVNULL)
    took = time.perf_counter() - start
    shutil.rmtree(out)
    return took


def time_run_many(jobs):
    start = time.perf_counter()
    results = rct.run_many(batch_runs(), jobs=jobs)
    took = time.perf_counter() - start
    assert len(results) == 100 and all(r.status in ("ok", "diverged") for r in results)
    return took


class Trivial(rct.Compensator):
    def learn(self, s):
        pass

    def compensate(self, s):
        return None


def per_sample_us(make, repeats):
    """The median wall time per sample over the repeats (the run's own figure)."""
    times = []
    for _ in range(repeats):
        r = make()
        times.append(1e6 * r.measures["wall_s"] / r.measures["samples"])
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--cli", default=os.path.join(here, "..", "build", "release", "rct"))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    if not os.access(a.cli, os.X_OK):
        sys.exit("python_bench: no rct command at %s (--cli)" % a.cli)

    with tempfile.TemporaryDirectory() as tmp:
        sweep = os.path.join(tmp, "batch.toml")
        sweep_file(sweep)
        cli_times, py_times = [], []
        for _ in range(a.repeats):  # alternated, so that a slow spell of the machine hits both
            cli_times.append(time_cli(a.cli, sweep, a.jobs))
            py_times.append(time_run_many(a.jobs))
    cli_s, py_s = statistics.median(cli_times), statistics.median(py_times)
    print("100 C++ runs at jobs=%d (median of %d): rct sweep %.3f s, rct.run_many %.3f s, "
          "ratio %.3f" % (a.jobs, a.repeats, cli_s, py_s, py_s / cli_s))

    rows = [
        ("uncompensated (C++)", lambda: rct.run(scheme="uncompensated", gains="low")),
        ("trivial (Python)", lambda: rct.run(compensator=Trivial, gains="low")),
        ("pid (C++)", lambda: rct.run(scheme="pid", gains="low", params={"pid.ki": 200.0})),
        ("pid (Python, numpy)", lambda: rct.run(compensator=IntegralAction, gains="low")),
    ]
    cost = {name: per_sample_us(make, 5) for name, make in rows}
    for name, us in cost.items():
        print("%-22s %7.2f us per sample" % (name, us))
    print("a trivial Python compensator costs %.2f us per sample; the numpy integral action "
          "%.2f us over the C++ pid scheme"
          % (cost["trivial (Python)"] - cost["uncompensated (C++)"],
             cost["pid (Python, numpy)"] - cost["pid (C++)"]))


if __name__ == "__main__":
    main()
