#!/usr/bin/env python3
"""Every kind of file rct writes, made to fail as a full or failing disk fails (tests/fault/
fault_inject.cpp, LD_PRELOAD): ENOSPC and EIO on write, a write cut short, fsync and rename
failing, a read-only file system. Each must leave the file as it was (no temporary beside it, no
torn row read as data), say in one line which file and why, exit non-zero, and after the fault
clears the same command must finish to the result of a run that met no fault.

    tests/fault/fault_test.py RCT_CLI SHIM WORK_DIR [--list]
"""

import csv
import io
import os
import shutil
import subprocess
import sys

CLI, SHIM, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
QUICK = ["--set", "sim.cycles=1", "--set", "sim.measure_cycle=1", "--set",
         "integrator.method=rk4"]

SWEEP = """[sweep]
description = "fault test: 15 short runs, 3 of them tuned"
[base]
"sim.cycles" = 1
"sim.measure_cycle" = 1
"integrator.method" = "rk4"
"sim.sample_time_s" = 0.004
[tuner]
log10_lo = -4.0
log10_hi = -2.0
global_evals = 3
local_evals = 1
[axes]
scheme = ["A", "B", "C"]
"learning.eta" = [1e-4, 3e-4, 1e-3, 3e-3, "tuned"]
"""

# Columns that hold wall-clock time: everything else must come out bit-identical.
TIMED = {"wall_s"}

failures = []


def rct(args, cwd, fault=None):
    env = dict(os.environ)
    for k in list(env):
        if k.startswith("RCT_FAULT_"):
            del env[k]
    if fault:
        env["LD_PRELOAD"] = SHIM
        # Under the asan preset the sanitizer's runtime would have to come first; the shim only
        # forwards, so the order does not matter here.
        env["ASAN_OPTIONS"] = ":".join(filter(None, [env.get("ASAN_OPTIONS"),
                                                     "verify_asan_link_order=0"]))
        env.update({"RCT_FAULT_" + k.upper(): str(v) for k, v in fault.items()})
    return subprocess.run([CLI] + args, cwd=cwd, env=env, capture_output=True, text=True)


def untimed(text):
    """A CSV's text without its wall-time columns."""
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return rows
    keep = [i for i, name in enumerate(rows[0]) if name not in TIMED]
    return [[r[i] for i in keep if i < len(r)] for r in rows]


def read(path):
    with open(path, newline="") as f:
        return f.read()


def temporaries(root):
    return [os.path.join(d, f) for d, _, files in os.walk(root) for f in files if ".tmp." in f]


def expect(ok, case, what):
    if not ok:
        failures.append("%s: %s" % (case, what))
        print("FAIL %s: %s" % (case, what))


def refused(case, p, names, cause, root):
    """The command failed, saying in one line the file and the cause, and left no temporary."""
    lines = p.stderr.strip().splitlines()
    expect(p.returncode != 0, case, "exit status 0")
    expect(len(lines) == 1, case, "stderr is not one line: %r" % p.stderr)
    expect(names in p.stderr, case, "stderr does not name %s: %r" % (names, p.stderr))
    expect(cause in p.stderr, case, "stderr does not give the cause %r: %r" % (cause, p.stderr))
    expect(temporaries(root) == [], case, "temporaries left: %s" % temporaries(root))


CAUSES = {"ENOSPC": "No space left on device", "EIO": "Input/output error",
          "EROFS": "Read-only file system"}


def run_outputs():
    """rct run --out: timeseries.csv (streamed) and metrics.csv."""
    # Four cycles: a time series of several MiB, more than the writer's buffer.
    args = ["run", "--scheme", "B", "--timeseries", "--set", "sim.cycles=4", "--set",
            "sim.measure_cycle=1", "--set", "integrator.method=rk4"]
    clean = os.path.join(WORK, "run-clean")
    p = rct(args + ["--out", clean], WORK)
    assert p.returncode == 0, p.stderr
    want = {f: read(os.path.join(clean, f)) for f in ("timeseries.csv", "metrics.csv")}
    assert len(want["timeseries.csv"]) > 3 << 20  # more than the writer's buffer: it streams
    cases = [
        ("timeseries.csv", {"op": "write", "errno": "ENOSPC", "after": 1 << 21}),  # mid-stream
        ("timeseries.csv", {"op": "write", "errno": "EIO", "after": 0}),
        ("timeseries.csv", {"op": "open", "errno": "EROFS"}),
        ("metrics.csv", {"op": "write", "errno": "ENOSPC", "after": 100}),  # cut short
        ("metrics.csv", {"op": "fsync", "errno": "EIO"}),
        ("metrics.csv", {"op": "rename", "errno": "EIO"}),
    ]
    for name, fault in cases:
        case = "rct run, %s, %s %s" % (name, fault["op"], fault["errno"])
        out = os.path.join(WORK, "run-fault")
        shutil.rmtree(out, ignore_errors=True)
        os.makedirs(out)
        for f in want:  # an earlier run's files: a failed write must leave them
            with open(os.path.join(out, f), "w") as h:
                h.write("earlier\n")
        p = rct(args + ["--out", out], WORK, dict(fault, match=name))
        refused(case, p, os.path.join(out, name), CAUSES[fault["errno"]], out)
        expect(read(os.path.join(out, name)) == "earlier\n", case, "%s was changed" % name)
        p = rct(args + ["--out", out], WORK)  # the fault cleared: the same command
        expect(p.returncode == 0, case, "rerun failed: %s" % p.stderr)
        expect(read(os.path.join(out, "timeseries.csv")) == want["timeseries.csv"], case,
               "rerun's timeseries.csv differs from a clean run's")
        expect(untimed(read(os.path.join(out, "metrics.csv"))) == untimed(want["metrics.csv"]),
               case, "rerun's metrics.csv differs from a clean run's")
    print("rct run: %d faults" % len(cases))
    return len(cases)


def sweep_outputs():
    """rct sweep: the shard file (a journal of rows), its manifest, a tuned run's trace; rct
    merge's output; the Slurm job scripts."""
    sweep = os.path.join(WORK, "fault-sweep.toml")
    with open(sweep, "w") as f:
        f.write(SWEEP)
    clean = os.path.join(WORK, "sweep-clean")
    assert rct(["sweep", sweep, "--out", clean, "--jobs", "2", "--quiet"], WORK).returncode == 0
    p = rct(["merge", clean, "-o", os.path.join(WORK, "clean.csv")], WORK)
    assert p.returncode == 0, p.stderr
    want = untimed(read(os.path.join(WORK, "clean.csv")))
    assert len(want) == 16 and len(os.listdir(os.path.join(clean, "traces"))) == 3
    header_bytes = len(read(os.path.join(clean, "shard-1-of-1.csv")).splitlines()[0]) + 1
    row_bytes = len(read(os.path.join(clean, "shard-1-of-1.csv"))) // 16
    cases = [
        # Mid-row on the shard: a row cut short by the disk filling, some rows already there.
        ("shard-1-of-1.csv", {"op": "write", "errno": "ENOSPC",
                              "after": header_bytes + 3 * row_bytes + row_bytes // 2}),
        ("shard-1-of-1.csv", {"op": "write", "errno": "EIO", "after": 0}),
        ("shard-1-of-1.csv", {"op": "open", "errno": "EROFS"}),
        ("manifest.txt", {"op": "write", "errno": "ENOSPC", "after": 0}),  # what the sweep is
        ("traces/", {"op": "write", "errno": "EIO", "after": 100}),  # a tuned run's trace
    ]
    n = 0
    for name, fault in cases:
        case = "rct sweep, %s, %s %s" % (name, fault["op"], fault["errno"])
        out = os.path.join(WORK, "sweep-fault")
        shutil.rmtree(out, ignore_errors=True)
        p = rct(["sweep", sweep, "--out", out, "--jobs", "2", "--quiet"], WORK,
                dict(fault, match=name))
        refused(case, p, name, CAUSES[fault["errno"]], WORK)
        shard = os.path.join(out, "shard-1-of-1.csv")
        if os.path.exists(shard):  # what is there is whole rows, each a row of the clean sweep
            text = read(shard)
            expect(text == "" or text.endswith("\n") or fault["op"] != "write", case,
                   "the shard ends in a torn row")
            rows = untimed(text)[1:]
            expect(all(r in want for r in rows), case, "a shard row is not one of the sweep's")
        p = rct(["sweep", sweep, "--out", out, "--jobs", "2", "--quiet"], WORK)
        expect(p.returncode == 0, case, "resume failed: %s" % p.stderr)
        merged = os.path.join(WORK, "merged.csv")
        p = rct(["merge", out, "-o", merged], WORK)
        expect(p.returncode == 0 and untimed(read(merged)) == want, case,
               "the resumed sweep's merge differs from a clean sweep's: %s" % p.stderr)
        n += 1
    # rct merge's output: the old file intact.
    case = "rct merge, ENOSPC"
    merged = os.path.join(WORK, "merged.csv")
    with open(merged, "w") as f:
        f.write("earlier\n")
    p = rct(["merge", clean, "-o", merged], WORK, {"match": "merged.csv", "after": 200})
    refused(case, p, merged, CAUSES["ENOSPC"], WORK)
    expect(read(merged) == "earlier\n", case, "merged.csv was changed")
    # Slurm job scripts.
    case = "rct sweep --emit slurm, ENOSPC"
    jobs = os.path.join(WORK, "slurm-fault")
    shutil.rmtree(jobs, ignore_errors=True)
    p = rct(["sweep", sweep, "--out", jobs, "--emit", "slurm", "--shards", "2"], WORK,
            {"match": ".sbatch", "after": 0})
    refused(case, p, ".sbatch", CAUSES["ENOSPC"], WORK)
    p = rct(["sweep", sweep, "--out", jobs, "--emit", "slurm", "--shards", "2"], WORK)
    expect(p.returncode == 0, case, "the scripts after the fault: %s" % p.stderr)
    print("rct sweep, merge, --emit slurm: %d faults" % (n + 2))
    return n + 2


EXPERIMENT = """claim_seeds = 1
[base]
"sim.cycles" = 1
"sim.measure_cycle" = 1
"integrator.method" = "rk4"
"sim.sample_time_s" = 0.004
[[config]]
table = 1
gains = "high"
scheme = "B"
signal = "v"
eta = 1e-3
timeseries = true
"""


def reproduce_outputs():
    """rct reproduce: its tables, time series and run.json; rct report's files."""
    experiment = os.path.join(WORK, "fault-experiment.toml")
    with open(experiment, "w") as f:
        f.write(EXPERIMENT)
    args = ["reproduce", "--experiment", experiment, "--no-plots", "--quiet", "--jobs", "1"]
    clean = os.path.join(WORK, "reproduce-clean")
    p = rct(args + ["--out", clean], WORK)
    assert p.returncode == 0, p.stderr
    names = sorted(f for f in os.listdir(clean) if f.endswith(".csv"))
    assert "table1.csv" in names, names
    cases = [("table1.csv", {"op": "write", "errno": "ENOSPC", "after": 0}),
             ("tables.md", {"op": "fsync", "errno": "EIO"}),
             ("run.json", {"op": "rename", "errno": "EIO"})]
    for name, fault in cases:
        case = "rct reproduce, %s, %s %s" % (name, fault["op"], fault["errno"])
        out = os.path.join(WORK, "reproduce-fault")
        shutil.rmtree(out, ignore_errors=True)
        os.makedirs(out)
        with open(os.path.join(out, name), "w") as h:
            h.write("earlier\n")
        p = rct(args + ["--out", out], WORK, dict(fault, match=name))
        refused(case, p, name, CAUSES[fault["errno"]], out)
        expect(read(os.path.join(out, name)) == "earlier\n", case, "%s was changed" % name)
        p = rct(args + ["--out", out], WORK)
        expect(p.returncode == 0, case, "rerun failed: %s" % p.stderr)
        for f in names:
            expect(untimed(read(os.path.join(out, f))) == untimed(read(os.path.join(clean, f))),
                   case, "rerun's %s differs from a clean run's" % f)
    # rct report over the clean reproduction.
    case = "rct report, ENOSPC"
    report = os.path.join(WORK, "report-fault")
    shutil.rmtree(report, ignore_errors=True)
    sweep = os.path.join(WORK, "sweep-clean")  # rct report reads sweeps
    p = rct(["report", sweep, "--out", report], WORK, {"match": report + "/", "after": 0})
    refused(case, p, report, CAUSES["ENOSPC"], WORK)
    p = rct(["report", sweep, "--out", report], WORK)
    expect(p.returncode == 0, case, "the report after the fault: %s" % p.stderr)
    print("rct reproduce, report: %d faults" % (len(cases) + 1))
    return len(cases) + 1


def not_a_directory():
    """An output path that is a file: one line, non-zero, nothing written."""
    case = "rct run --out FILE"
    path = os.path.join(WORK, "a-file")
    with open(path, "w") as f:
        f.write("mine\n")
    p = rct(["run", "--scheme", "B", "--out", path] + QUICK, WORK)
    lines = p.stderr.strip().splitlines()
    expect(p.returncode != 0 and len(lines) == 1 and path in p.stderr, case,
           "exit %d, stderr %r" % (p.returncode, p.stderr))
    expect(read(path) == "mine\n", case, "the file was changed")
    return 1


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    total = run_outputs() + sweep_outputs() + reproduce_outputs() + not_a_directory()
    if failures:
        print("%d of %d fault cases failed" % (len(failures), total))
        sys.exit(1)
    print("all %d fault cases: the old file intact, one line naming file and cause, a clean "
          "rerun" % total)


if __name__ == "__main__":
    main()
