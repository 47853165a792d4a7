#!/usr/bin/env python3
"""Compare a compensator written in Python with the C++ schemes, from the command line.

    PYTHONPATH=build/release/python python3 examples/compare.py [--gains high|low] [--cost]

Prints E_p, E_v and the wall time per sample of: the uncompensated loop, Scheme B at the paper's
eta, the C++ pid scheme, and the same integral action written in numpy (rct.Compensator). With
--cost, each is run 5 times and the median time per sample is printed, with the Python
compensator's cost per sample over the C++ one's.
"""

import argparse
import statistics

import numpy as np

import rct


class IntegralAction(rct.Compensator):
    """The pid scheme (src/rct/schemes/pid.cpp) in numpy: z_k = clip(z + T e_k), phi_a = K_I z."""

    def __init__(self, ki=200.0, limit=0.1):
        self.ki, self.limit, self.z = ki, limit, np.zeros(3)

    def compensate(self, s):
        self.z = np.clip(self.z + s.T * s.e, -self.limit, self.limit)
        return rct.Compensation(phi_a=self.ki * self.z)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gains", default="low", choices=["high", "low"])
    ap.add_argument("--cost", action="store_true", help="median time per sample over 5 runs")
    a = ap.parse_args()
    runs = {
        "uncompensated": lambda: rct.run(scheme="uncompensated", gains=a.gains),
        "B (eta 2e-3)": lambda: rct.run(scheme="B", gains=a.gains, eta=2e-3),
        "pid (C++)": lambda: rct.run(scheme="pid", gains=a.gains, params={"pid.ki": 200.0}),
        "pid (Python)": lambda: rct.run(compensator=IntegralAction(200.0), gains=a.gains),
    }
    repeats = 5 if a.cost else 1
    per_sample = {}
    print("%-14s %12s %12s %14s" % ("run", "Ep", "Ev", "us per sample"))
    for name, make in runs.items():
        times = []
        for _ in range(repeats):
            r = make()
            times.append(1e6 * r.measures["wall_s"] / r.measures["samples"])
        per_sample[name] = statistics.median(times)
        print("%-14s %12.4g %12.4g %14.2f" % (name, r.Ep, r.Ev, per_sample[name]))
    if a.cost:
        print("a Python compensator's cost per sample over the C++ one: %.2f us"
              % (per_sample["pid (Python)"] - per_sample["pid (C++)"]))


if __name__ == "__main__":
    main()
