# rct from Python against the command line (bit for bit), across job counts, with a compensator
# written in Python against the C++ scheme it re-implements, and on bad input.
import csv
import math
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import rct


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def same(a, b):
    """Equal as doubles, NaN equal to NaN."""
    return a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b))


def as_value(text):
    """A metrics.csv parameter cell as rct.Result.parameters holds it."""
    if text in ("true", "false"):
        return text == "true"
    try:
        return tuple(float(x) for x in text.split(",")) if "," in text else float(text)
    except ValueError:
        return text


def test_run_gives_the_command_lines_measures_and_time_series_bit_for_bit(cli, empty_cwd):
    args = ["--scheme", "B", "--gains", "low", "--set", "task.centre_m=0.5,0.16,0.1"]
    subprocess.run([cli, "run", *args, "--out", "out", "--timeseries"], check=True,
                   capture_output=True)
    r = rct.run(scheme="B", gains="low", timeseries=True, params={"task.centre_m": [0.5, 0.16, 0.1]})
    header, rows = read_csv("out/metrics.csv")
    row = dict(zip(header, rows[0]))
    for k, v in r.measures.items():
        if k == "wall_s":
            continue
        want = row[k] if k == "status" else (None if row[k] == "" else float(row[k]))
        assert same(v, want), k
    assert r.Ep == float(row["Ep"]) and r.Ev == float(row["Ev"]) and r.Ec == float(row["Ec"])
    assert r.parameters["scheme"] == "B" and r.parameters["gains.set"] == "low"
    assert r.parameters["task.centre_m"] == (0.5, 0.16, 0.1)
    assert r.parameters["gains.kp"] == (25.0, 25.0, 25.0)  # a triple is always three values
    for k, v in r.parameters.items():
        want = as_value(row[k])
        if isinstance(v, tuple) and not isinstance(want, tuple):
            want = (want,) * 3
        assert v == want, k
    assert isinstance(r.measures["samples"], int) and r.diverged_at_s is None
    header, rows = read_csv("out/timeseries.csv")
    assert list(r.timeseries) == header
    for j, name in enumerate(header):
        column = np.array([float(x[j]) for x in rows])
        assert np.array_equal(r.timeseries[name], column, equal_nan=True), name
    frame = r.to_pandas()
    assert list(frame.columns) == header and len(frame) == len(rows)


def test_run_many_is_in_input_order_and_the_same_for_any_job_count():
    runs = [{"scheme": s, "gains.set": g, "sim.cycles": 2, "integrator.method": "rk4"}
            for s in ("A", "uncompensated", "C", "pid") for g in ("high", "low")]
    one = rct.run_many(runs, jobs=1)
    two = rct.run_many(runs, jobs=2)
    assert [r.parameters["scheme"] for r in one] == [r["scheme"] for r in runs]
    assert [r.parameters["gains.set"] for r in two] == [r["gains.set"] for r in runs]
    for a, b in zip(one, two):
        assert {k: v for k, v in a.measures.items() if k != "wall_s"} == \
            {k: v for k, v in b.measures.items() if k != "wall_s"}
    single = rct.run(params=runs[2])
    assert single.Ep == one[2].Ep


class PythonPid(rct.Compensator):
    """The pid scheme (src/rct/schemes/pid.cpp) in numpy: z_k = clip(z + T e_k), phi_a = K_I z."""

    def __init__(self, ki=200.0, limit=1.0):
        self.ki, self.limit = ki, limit
        self.z = np.zeros(3)

    def compensate(self, s):
        self.z = np.clip(self.z + s.T * s.e, -self.limit, self.limit)
        return rct.Compensation(phi_a=self.ki * self.z)


def test_a_python_compensator_matches_the_cxx_scheme_it_re_implements():
    keys = {"gains.set": "low", "sim.cycles": 2, "integrator.method": "rk4",
            "pid.integral_limit_rad_s": 1.0}
    cxx = rct.run(scheme="pid", params=dict(keys, **{"pid.ki": 200.0}))
    py = rct.run(compensator=PythonPid(200.0, 1.0), params=keys)
    assert py.status == "ok" and py.parameters["scheme"] == "python:PythonPid"
    assert abs(py.Ep - cxx.Ep) <= 1e-9 * cxx.Ep
    plain = rct.run(scheme="uncompensated", params=keys)
    assert py.Ep < plain.Ep / 2  # the integral action does something


def test_tune_takes_numpy_integers_as_counts():
    t = rct.tune(scheme="B", params={"sim.cycles": 1, "sim.measure_cycle": 1},
                 tuner={"global_evals": np.int64(3), "local_evals": np.int32(0)})
    assert 1 <= t.evaluations <= 3


def test_tune_finds_the_gain_the_cxx_tuner_finds_for_a_python_compensator():
    keys = {"gains.set": "low", "sim.cycles": 2, "integrator.method": "rk4",
            "pid.integral_limit_rad_s": 1.0}
    tuner = {"global_evals": 6, "local_evals": 4}
    cxx = rct.tune(scheme="pid", params=keys, lo=1.0, hi=10**2.3, tuner=tuner)
    py = rct.tune(compensator=PythonPid, attribute="ki", params=keys, lo=1.0, hi=10**2.3,
                  tuner=tuner)
    assert cxx.key == "pid.ki" and py.key == "ki" and cxx.found and py.found
    assert py.result.parameters["scheme"] == "python:PythonPid"
    assert abs(py.value - cxx.value) <= 1e-9 * cxx.value
    assert py.evaluations == cxx.evaluations == len(cxx.trace)
    assert cxx.result.parameters["pid.ki"] == (cxx.value,) * 3
    assert rct.run(scheme="pid", params=dict(keys, **{"pid.ki": cxx.value})).Ep == cxx.result.Ep


def test_tuner_bounds_are_in_the_gains_own_units_and_refused_before_any_run(empty_cwd):
    keys = {"sim.cycles": 1, "sim.measure_cycle": 1, "integrator.method": "rk4"}
    tuner = {"global_evals": 4, "local_evals": 0}
    t = rct.tune(scheme="B", params=keys, lo=1e-5, hi=1e-3, tuner=tuner)
    assert t.found and all(1e-5 <= e["value"] <= 1e-3 for e in t.trace)
    assert min(e["value"] for e in t.trace) < 1e-4 < max(e["value"] for e in t.trace)
    # The trace says None where a run did not diverge, as Result does.
    assert all(e["diverged_at_s"] is None for e in t.trace if not e["diverged"])
    # A Python compensator's attribute: a gain of 10^10000 was once what lo=1, hi=1e4 meant.
    ki = rct.tune(compensator=PythonPid, attribute="ki", params=keys, lo=1, hi=1e4, tuner=tuner)
    assert all(1 <= e["value"] <= 1e4 for e in ki.trace)
    # The axis is an option: a grid on the log axis is log-spaced, on the linear one evenly spaced.
    grid = {"global_algorithm": "GRID", "local_algorithm": "GOLDEN", "global_evals": 4,
            "local_evals": 0}
    for scale, want in (("log", [100, 100 * 4 ** (1 / 3), 100 * 4 ** (2 / 3), 400]),
                        ("linear", [100, 200, 300, 400])):
        for t in (rct.tune(compensator=PythonPid, attribute="ki", params=keys, lo=100, hi=400,
                           tuner=dict(grid, scale=scale)),
                  rct.tune(scheme="pid", params=keys, lo=100, hi=400, tuner=dict(grid, scale=scale))):
            assert np.allclose([e["value"] for e in t.trace], want, rtol=1e-12), scale
            assert t.scale == scale
            if scale == "linear":  # the bounds are the gains given, to the last bit
                assert [e["value"] for e in t.trace] == want
    with pytest.raises(ValueError, match=r"tuner.scale: 'cubic': expected \"log\" or \"linear\""):
        rct.tune(scheme="B", tuner={"scale": "cubic"})
    with pytest.warns(UserWarning, match=r"tuner scale \"linear\" over 3 decades"):
        rct.tune(scheme="pid", params=keys, lo=1, hi=1000, tuner=dict(grid, scale="linear"))
    for lo, hi, message in ((0, 1, r"lo = 0: expected a positive, finite gain"),
                            (-1e-3, 1e-2, r"lo = -0.001: expected a positive"),
                            (1e-5, math.inf, r"hi = inf: expected a positive, finite"),
                            (1e-5, math.nan, r"hi = nan: expected a positive"),
                            (1e-2, 1e-3, r"lo = 0.01 must be below hi = 0.001"),
                            (1e-3, 1e-3, r"lo = 0.001 must be below hi = 0.001")):
        with pytest.raises(ValueError, match=message):
            rct.tune(scheme="B", params=keys, lo=lo, hi=hi, tuner=tuner)
        with pytest.raises(ValueError, match=message):
            rct.tune(compensator=PythonPid, attribute="ki", params=keys, lo=lo, hi=hi)
    with pytest.raises(TypeError, match=r"lo: expected a number \(the gain in its own units\), "
                                        r"not str"):
        rct.tune(scheme="B", lo="1e-5")
    assert os.listdir(empty_cwd) == []


class CountedPid(PythonPid):
    """PythonPid that counts the runs it starts (its first compensate of a run)."""

    runs = 0

    def __init__(self):
        super().__init__()
        self.started = False

    def compensate(self, s):
        if not self.started:
            CountedPid.runs += 1
            self.started = True
        return super().compensate(s)


def test_a_python_tune_runs_each_candidate_once_and_returns_that_run():
    keys = {"gains.set": "low", "sim.cycles": 1, "sim.measure_cycle": 1, "integrator.method": "rk4"}
    CountedPid.runs = 0
    t = rct.tune(compensator=CountedPid, attribute="ki", params=keys, lo=1, hi=1e3,
                 tuner={"global_evals": 5, "local_evals": 3})
    assert t.found and CountedPid.runs == t.evaluations == len(t.trace)
    best = [e for e in t.trace if e["value"] == t.value]
    assert len(best) == 1 and best[0]["objective"] == t.result.Ep == t.objective


class ResettablePid(PythonPid):
    def reset(self):
        self.z = np.zeros(3)


def test_a_compensator_is_a_class_or_an_instance_by_one_rule(empty_cwd):
    keys = {"gains.set": "low", "sim.cycles": 2, "integrator.method": "rk4"}
    by_class = rct.run(compensator=PythonPid, params=keys)
    assert by_class.parameters["scheme"] == "python:PythonPid"
    assert by_class.Ep == rct.run(compensator=PythonPid(), params=keys).Ep
    assert rct.run(compensator=lambda: PythonPid(100.0), params=keys).Ep != by_class.Ep
    # An instance runs once as it is; again only through its reset().
    once = PythonPid()
    assert rct.run(compensator=once, params=keys).Ep == by_class.Ep
    with pytest.raises(ValueError, match=r"^compensator: this PythonPid instance has run already "
                                         r"and its state would carry over: pass the class"):
        rct.run(compensator=once, params=keys)
    again = ResettablePid()
    assert [rct.run(compensator=again, params=keys).Ep for _ in range(2)] == [by_class.Ep] * 2
    # tune runs a deep copy of an instance per candidate and leaves the instance alone.
    template = PythonPid(ki=7.0)
    t = rct.tune(compensator=template, attribute="ki", params=keys, lo=1, hi=1e3,
                 tuner={"global_evals": 3, "local_evals": 0})
    assert t.found and template.ki == 7.0 and not np.any(template.z)
    assert t.result.parameters["scheme"] == "python:PythonPid"
    with pytest.raises(TypeError, match=r"^compensator: <lambda>\(\) gave int, not an "
                                        r"rct.Compensator$"):
        rct.run(compensator=lambda: 3, params=keys)
    with pytest.raises(TypeError, match=r"compensator: expected an rct.Compensator, its class or "
                                        r"a factory, not int"):
        rct.tune(compensator=3, attribute="ki", lo=1, hi=10)
    assert os.listdir(empty_cwd) == []


def test_an_instance_refused_before_its_run_may_run_and_tune_resets_a_used_one():
    keys = {"gains.set": "low", "sim.cycles": 1, "sim.measure_cycle": 1,
            "integrator.method": "rk4"}
    fresh = rct.run(compensator=PythonPid, params=keys).Ep
    k = PythonPid()
    with pytest.raises(ValueError, match="sim.cycles"):
        rct.run(compensator=k, params=dict(keys, **{"sim.cycles": -1}))
    assert rct.run(compensator=k, params=keys).Ep == fresh  # the refused call did not use it
    used = PythonPid()
    rct.run(compensator=used, params=keys)
    with pytest.raises(ValueError, match="has run already"):
        rct.tune(compensator=used, attribute="ki", params=keys, lo=1, hi=10)
    r = ResettablePid()
    rct.run(compensator=r, params=keys)
    t = rct.tune(compensator=r, attribute="ki", params=keys, lo=1, hi=1e3,
                 tuner={"global_evals": 2, "local_evals": 0})
    assert t.found
    with pytest.raises(ValueError, match=r"^unknown parameter 'lo' \(lo= is tune's and sweep's "
                                         r"argument, not this call's\)$"):
        rct.run(lo=1)
    with pytest.raises(ValueError, match=r"^run 0: unknown parameter 'config' \(config= is "):
        rct.run_many([{"config": "x.toml"}])
    with pytest.raises(ValueError, match=r"^run 1: unknown parameter 'sim.cyclez'"):
        rct.run_many([dict(keys, scheme="B"), dict(keys, compensator=PythonPid,
                                                    **{"sim.cyclez": 1})])
    with pytest.raises(ValueError, match=r"grid: expected at least one axis"):
        rct.sweep({})
    assert rct.run_many([dict(keys, scheme="B")], jobs=1.0)[0].status == "ok"
    with pytest.raises(TypeError, match=r"jobs: expected a count, not str"):
        rct.run_many([keys], jobs="2")


def test_a_tune_that_finds_nothing_has_no_objective():
    # Every candidate of eta in [0.3, 1] diverges at high gains.
    t = rct.tune(scheme="A", params={"sim.cycles": 2}, lo=0.3, hi=1.0,
                 tuner={"global_evals": 3, "local_evals": 0})
    assert not t.found and t.value is None and math.isnan(t.objective)
    assert all(e["diverged"] and e["diverged_at_s"] > 0 for e in t.trace)


def test_keys_and_values_as_numpy_and_typos_give_them(empty_cwd):
    one = {"sim.measure_cycle": 1, "integrator.method": "rk4"}
    # A whole float (what np.linspace gives) is a count for an integer key, and the same number
    # for any other key.
    assert rct.run(sim__cycles=np.linspace(1, 3, 3)[0], params=one).status == "ok"
    assert (rct.run(params=dict(one, **{"sim.cycles": 1.0, "task.tilt_deg": 45.0})).Ep
            == rct.run(params=dict(one, **{"sim.cycles": 1, "task.tilt_deg": 45})).Ep)
    assert rct.run(params=dict(one, **{"sim.cycles": 1,
                                       "sensing.encoder_counts": [1000.0, 800.0, 1000.0]})).status == "ok"
    with pytest.raises(ValueError, match=r"sim.cycles.*whole number"):
        rct.run(sim__cycles=1.5)
    with pytest.raises(ValueError, match=r"^unknown parameter 'learning.etta' "
                                         r"\(did you mean 'learning.eta'\?\)$"):
        rct.run(params={"learning.etta": 1e-3})
    with pytest.raises(ValueError, match=r"unknown parameter 'timeserie' \(did you mean "
                                         r"'timeseries'\?\)"):
        rct.run(timeserie=True)
    with pytest.raises(ValueError, match=r"unknown parameter 'zzz' \(see rct.params\(\)\)"):
        rct.run(zzz=1)
    with pytest.raises(TypeError, match=r"params: expected a mapping of dotted keys to values "
                                        r".* not list"):
        rct.run(params=[("learning.eta", 1e-3)])
    with pytest.raises(ValueError, match=r"^run 1: unknown parameter 'gains.kpp' \(did you mean "
                                         r"'gains.kp'\?\)$"):
        rct.run_many([{"scheme": "B"}, {"gains.kpp": 3}])
    with pytest.raises(ValueError, match=r"^unknown parameter 'gain' \(did you mean 'gains'\?\)"):
        rct.run(gain="low")
    assert rct.__version__ == rct.version().split()[1] and rct.__version__[0].isdigit()
    assert os.listdir(empty_cwd) == []


def test_bad_input_is_the_right_exception_with_the_clis_message(empty_cwd):
    with pytest.raises(ValueError, match="unknown parameter 'sim.cycle'"):
        rct.run(params={"sim.cycle": 2})
    with pytest.raises(ValueError, match="sim.cycles"):
        rct.run(params={"sim.cycles": 0})
    with pytest.raises(KeyError, match="unknown scheme 'Z'; valid: A, B, C"):
        rct.run(scheme="Z")
    # A misspelt name is suggested: a registry's, or any key's choice (the C++ message, extended).
    with pytest.raises(KeyError, match=r"unknown scheme 'b' \(did you mean 'B'\?\); valid: A, B"):
        rct.run(scheme="b")
    with pytest.raises(KeyError, match=r"unknown training signal 'vpd' \(did you mean 'vPD'\?\)"):
        rct.run(scheme="B", signal="vpd")
    with pytest.raises(rct.ConfigError, match=r"^params: gains.set: gain set 'hgih' is not one of: "
                                              r"high, low \(did you mean 'high'\?\)$"):
        rct.run(gains="hgih")
    with pytest.raises(rct.ConfigError, match=r"'rk45' is not one of: .* \(did you mean 'rk4'\?\)$"):
        rct.run(integrator__method="rk45")
    with pytest.raises(rct.ConfigError, match=r"^run 0: .*'hgih' is not one of: high, low \(did "):
        rct.run_many([{"gains": "hgih"}])
    with pytest.raises(ValueError, match=r"^tuner: unknown setting 'global_eval' \(global_evals, "
                                         r".*\) \(did you mean 'global_evals'\?\)$"):
        rct.tune(scheme="B", tuner={"global_eval": 3})
    with pytest.raises(ValueError, match=r"tuner.objective: 'ep': expected \"Ep\", \"Ev\" or "
                                         r"\"Ec\" \(did you mean 'Ep'\?\)$"):
        rct.tune(scheme="B", tuner={"objective": "ep"})
    # A wrong type is named with what is expected.
    for call, message in ((lambda: rct.run(timeseries="no"), r"^timeseries: expected True or "
                                                             r"False, not str$"),
                          (lambda: rct.run_many([{"timeseries": 1}]), r"^run 0: timeseries: "),
                          (lambda: rct.run(signal=3), r"^signal: expected a name \(str\), not int$"),
                          (lambda: rct.run(scheme=None, gains=1.0), r"^gains: expected a name")):
        with pytest.raises(TypeError, match=message):
            call()
    with pytest.raises(KeyError, match="unknown training signal"):
        rct.run(scheme="A", signal="w")
    with pytest.raises(KeyError, match="unknown training signal 'w'; valid: v, vP, vPD"):
        rct.run(params={"signal": "w"})
    with pytest.raises(TypeError, match="tuner.global_evals"):
        rct.tune(scheme="B", tuner={"global_evals": "ten"})
    # The tuner's settings are read by the one table: its rules and words.
    with pytest.raises(ValueError, match=r"tuner.global_evals: -1: expected a count >= 0"):
        rct.tune(scheme="B", tuner={"global_evals": -1})
    with pytest.raises(TypeError, match=r"tuner.local_evals: True is not a value of the right kind"):
        rct.tune(scheme="B", tuner={"local_evals": True})
    with pytest.raises(ValueError, match=r"tuner.objective: 'Eq': expected \"Ep\", \"Ev\" or \"Ec\""):
        rct.tune(scheme="B", tuner={"objective": "Eq"})
    with pytest.raises(ValueError, match=r"tuner: unknown setting 'log10_lo' \(global_evals, "):
        rct.tune(scheme="B", tuner={"log10_lo": -5})
    with pytest.raises(AttributeError, match="no attribute 'kii'"):
        rct.tune(compensator=PythonPid, attribute="kii", lo=1.0, hi=10.0)
    with pytest.raises(ValueError, match="gains.kp"):
        rct.run(params={"gains.kp": -1.0})
    with pytest.raises(TypeError, match=r"^sim.cycles: expected a number, a bool, a string or a "
                                        r"list of numbers, not object$"):
        rct.run(params={"sim.cycles": object()})
    with pytest.raises(TypeError, match=r"^scheme: expected .* not list$"):
        rct.run(scheme=["A"])
    with pytest.raises(ValueError, match="has no learning gain"):
        rct.tune(scheme="uncompensated")
    with pytest.raises(ValueError, match="stability guard"):
        rct.tune(compensator=PythonPid, attribute="ki", lo=1.0, hi=10.0,
                 tuner={"guard_cycles": 5})
    with pytest.raises(ValueError, match="needs attribute="):
        rct.tune(compensator=PythonPid)
    with pytest.raises(ValueError, match="run 1: "):
        rct.run_many([{"scheme": "A"}, {"sim.cycles": -3}])
    assert os.listdir(empty_cwd) == []


class Raises(rct.Compensator):
    gamma = 0.0

    def compensate(self, s):
        if s.k == 100:
            raise ZeroDivisionError("compensator failed at sample 100")


class WrongShape(rct.Compensator):
    def compensate(self, s):
        return rct.Compensation(phi_a=np.zeros(2))


class WrongType(rct.Compensator):
    def compensate(self, s):
        return (0.0, 0.0, 0.0)


class GoesNan(rct.Compensator):
    def compensate(self, s):
        return rct.Compensation(phi_q=np.array([0.0, np.nan if s.k >= 250 else 0.0, 0.0]))


def test_a_non_finite_compensation_is_a_diverged_result_naming_sample_and_time():
    r = rct.run(compensator=GoesNan, params={"sim.cycles": 1, "sim.measure_cycle": 1,
                                             "integrator.method": "rk4"})
    assert r.diverged and r.status == "diverged" and r.diverged_at_s == pytest.approx(0.25)
    assert r.message.startswith("the compensator's Compensation.phi_q, joint 2, was nan at "
                                "sample 250, t = 0.25 s (")
    assert math.isnan(r.Ep)


def test_a_python_compensators_result_reruns_from_its_parameters_and_samples_say_what_they_are():
    keys = {"gains.set": "low", "sim.cycles": 1, "sim.measure_cycle": 1,
            "integrator.method": "rk4"}
    r = rct.run(compensator=PythonPid, params=keys)
    again = rct.run(compensator=PythonPid, params=r.parameters)
    assert again.Ep == r.Ep and again.parameters["scheme"] == "python:PythonPid"
    with pytest.raises(ValueError, match=r"^scheme 'python:PythonPid' is a Python compensator's: "
                                         r"rerun it with compensator=PythonPid"):
        rct.run(params=r.parameters)
    with pytest.raises(ValueError, match=r"scheme 'python:PythonPid' is a Python compensator's"):
        rct.run(compensator=GoesNan, params=r.parameters)
    for name in ("k", "t", "T", "q_des", "qdot_des", "qddot_des", "q", "qdot", "e", "edot",
                 "eddot", "kp", "kd"):
        assert len(getattr(rct.Sample, name).__doc__ or "") > 10, name
    assert "diverged" in rct.Result.diverged.__doc__


def test_an_unknown_scheme_from_a_config_file_is_a_key_error(tmp_path):
    (tmp_path / "z.toml").write_text('scheme = "Z"\n')
    with pytest.raises(KeyError, match=r"unknown scheme 'Z'; valid: A, B, C"):
        rct.run(config=tmp_path / "z.toml")
    with pytest.raises(KeyError, match=r"unknown scheme 'Z'"):
        rct.run_many([{}], config=tmp_path / "z.toml")


def test_a_results_row_is_typed_as_read_sweep_types_a_sweeps():
    pd = pytest.importorskip("pandas")
    r = rct.run(params={"sim.cycles": 1, "sim.measure_cycle": 1, "integrator.method": "rk4"})
    row = r.to_pandas()
    assert len(row) == 1 and pd.api.types.is_float_dtype(row["diverged_at_s"])
    assert math.isnan(row["diverged_at_s"][0])
    assert list(row[["task.centre_m_1", "task.centre_m_2", "task.centre_m_3"]].iloc[0]) == \
        list(r.parameters["task.centre_m"])
    assert row["gains.kp_1"][0] == r.parameters["gains.kp"][0] and "gains.kp" not in row
    assert row["sim.cycles"][0] == 1 and row["status"][0] == "ok"


def test_run_many_takes_runs_vocabulary_compensators_and_time_series():
    one = {"sim__cycles": 1, "sim.measure_cycle": 1, "integrator.method": "rk4"}
    runs = [dict(one, scheme="B", gains="low", eta=1e-3),
            dict(one, compensator=PythonPid),
            dict(one, scheme="A", timeseries=True),
            dict(one, params={"scheme": "C", "gains.set": "low"})]
    many = rct.run_many(runs, jobs=-1)
    alone = [rct.run(**{k.replace(".", "__"): v for k, v in r.items()}) for r in runs]
    assert [m.Ep for m in many] == [a.Ep for a in alone]
    assert many[0].parameters["gains.set"] == "low" and many[0].parameters["learning.eta"] == 1e-3
    assert many[1].parameters["scheme"] == "python:PythonPid"
    assert many[2].timeseries is not None and many[0].timeseries is None
    with pytest.raises(ValueError, match=r"^run 3: .*sim.cycles"):
        rct.run_many([dict(one, compensator=PythonPid)] * 3 + [{"sim.cycles": -3}])
    with pytest.raises(ValueError, match=r"jobs = 0: expected a count >= 1, or -1"):
        rct.run_many([one], jobs=0)
    with pytest.raises(TypeError, match=r"^run 0: expected a dict of run\(\)'s arguments"):
        rct.run_many([("scheme", "B")])


SWEEP = """[sweep]
description = "rct.sweep against the command line"
[base]
"sim.cycles" = 1
"sim.measure_cycle" = 1
"integrator.method" = "rk4"
[tuner]
log10_lo = -4.0
log10_hi = -2.0
global_evals = 3
local_evals = 1
[axes]
scheme = ["B", "uncompensated"]
"learning.eta" = [1e-4, "tuned"]
"gains.set" = ["high", "low"]
"""


def test_sweep_gives_the_command_lines_rows(tmp_path):
    pd = pytest.importorskip("pandas")
    (tmp_path / "s.toml").write_text(SWEEP)
    cli = os.environ["RCT_CLI"]
    subprocess.run([cli, "sweep", str(tmp_path / "s.toml"), "--out", str(tmp_path / "d"),
                    "--quiet"], check=True)
    subprocess.run([cli, "merge", str(tmp_path / "d"), "--out", str(tmp_path / "m.csv")],
                   check=True)
    grid = {"scheme": ["B", "uncompensated"], "eta": [1e-4, "tuned"], "gains": ["high", "low"]}
    common = {"sim__cycles": 1, "sim.measure_cycle": 1, "integrator.method": "rk4"}
    ours = rct.sweep(grid, jobs=2, tuner={"global_evals": 3, "local_evals": 1}, lo=1e-4, hi=1e-2,
                     **common)
    theirs = rct.read_sweep(tmp_path / "m.csv")
    assert len(ours) == 6  # uncompensated has no eta: its two runs per gain set are one
    pd.testing.assert_frame_equal(ours, theirs)
    # The same runs as a list, at one job: the same frame.
    listed = [dict(common, scheme=s, eta=e, gains=g) for s in grid["scheme"]
              for e in grid["eta"] for g in grid["gains"]]
    pd.testing.assert_frame_equal(
        rct.sweep(listed, jobs=1, tuner={"global_evals": 3, "local_evals": 1}, lo=1e-4, hi=1e-2),
        theirs)
    with pytest.raises(ValueError, match=r"grid axis 'scheme': expected a non-empty list"):
        rct.sweep({"scheme": []})
    with pytest.raises(ValueError, match=r"^run 0: sweep runs the C\+\+ schemes"):
        rct.sweep([{"compensator": PythonPid}])


class Clock(rct.Compensator):
    def __init__(self):
        self.seen = []

    def compensate(self, s):
        self.seen.append((s.k, s.k_cycle, s.period, s.T))


class ResetRaises(PythonPid):
    def reset(self):
        raise RuntimeError("cannot reset")


def test_a_sample_says_where_in_its_cycle_it_is_and_a_failing_reset_is_the_callers():
    c = Clock()
    rct.run(compensator=c, params={"sim.cycles": 2, "sim.measure_cycle": 2,
                                   "sim.sample_time_s": 4e-3, "integrator.method": "rk4"})
    ks = [k for k, _, _, _ in c.seen]
    assert all(kc == k % 1000 and p == 4.0 and T == 4e-3 for k, kc, p, T in c.seen)
    assert 0 in ks and 999 in ks and 1000 in ks  # the second cycle starts at k_cycle 0 again
    keys = {"sim.cycles": 1, "sim.measure_cycle": 1, "integrator.method": "rk4"}
    once = ResetRaises()
    rct.run(compensator=once, params=keys)
    with pytest.raises(RuntimeError, match="cannot reset"):
        rct.run(compensator=once, params=keys)
    assert rct.run(params=keys).status == "ok"


class InterruptingArray:
    """A value whose conversion to an array is where a Ctrl-C lands."""

    def __array__(self, dtype=None, copy=None):
        raise KeyboardInterrupt


class InterruptedWhileConverting(rct.Compensator):
    def compensate(self, s):
        if s.k == 50:
            return rct.Compensation(phi_a=InterruptingArray())


ONE_CYCLE = {"sim.cycles": 1, "sim.measure_cycle": 1}


def test_a_ctrl_c_while_a_compensation_is_converted_is_a_keyboard_interrupt():
    # It once came out as the field's ValueError (the conversion cleared it): seen as a failure of
    # test_ctrl_c_stops_a_long_call under load.
    with pytest.raises(KeyboardInterrupt):
        rct.run(compensator=InterruptedWhileConverting(), params=ONE_CYCLE)
    assert rct.run(params=ONE_CYCLE).status == "ok"


def test_an_exception_in_a_python_compensator_stops_the_run_with_that_exception(empty_cwd):
    keys = {"sim.cycles": 2, "integrator.method": "rk4"}
    with pytest.raises(ZeroDivisionError, match="at sample 100") as e:
        rct.run(compensator=Raises(), params=keys)
    assert any(t.name == "compensate" for t in e.traceback)
    with pytest.raises(ValueError, match=r"Compensation.phi_a: expected 3 numbers .*shape \(2,\)"):
        rct.run(compensator=WrongShape(), params=keys)
    with pytest.raises(TypeError, match="rct.Compensation or None, not tuple"):
        rct.run(compensator=WrongType(), params=keys)
    with pytest.raises(ZeroDivisionError, match="at sample 100"):  # through the tuner, too
        rct.tune(compensator=Raises, attribute="gamma", lo=1.0, hi=10.0, params=keys,
                 tuner={"global_evals": 3, "local_evals": 0})
    with pytest.raises(ValueError, match="compensator= replaces the scheme"):
        rct.run(scheme="B", compensator=PythonPid())
    assert rct.run(params=keys).status == "ok"  # the process is alive and well
    assert os.listdir(empty_cwd) == []


def test_a_diverging_run_is_a_result():
    r = rct.run(scheme="A", gains="high", eta=0.5, params={"sim.cycles": 2})
    assert r.diverged and r.status == "diverged" and 0 < r.diverged_at_s < 8
    assert math.isnan(r.Ep) and r.message


LONG = {
    "run_many": 'rct.run_many([{"scheme": "B", "sim.cycles": 400}] * 8, jobs=2)',
    "run": 'rct.run(scheme="B", sim__cycles=1000)',
    "tune": 'rct.tune(scheme="B", sim__cycles=100)',
    "python": "rct.run(compensator=P(), sim__cycles=1000)",
    "python_tune": 'rct.tune(compensator=P, attribute="gain", lo=1, hi=10, sim__cycles=100)',
    "sweep": 'rct.sweep({"scheme": ["A", "B"], "gains": ["high", "low"]}, jobs=2, '
             'sim__cycles=400)',
}


@pytest.mark.parametrize("call", sorted(LONG))
def test_ctrl_c_stops_a_long_call(call):
    script = textwrap.dedent("""
        import sys, rct
        class P(rct.Compensator):
            gain = 1.0
            def compensate(self, s):
                return rct.Compensation(phi_a=[0.0, 0.0, 0.0])
        print("ready", flush=True)
        %s
        print("finished", flush=True)
    """) % LONG[call]
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(rct.__file__)))
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=env)
    line = p.stdout.readline().strip()
    assert line == "ready", p.stderr.read()
    time.sleep(1.0)
    start = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert time.monotonic() - start < 5  # measured: 0.02 s
    assert "KeyboardInterrupt" in err and "finished" not in out
    assert p.returncode != 0


def test_file_formats_are_the_readers_declarations(tmp_path, cli):
    f = rct.file_formats()
    assert list(f) == ["experiment", "sweep", "calibration", "robot"]
    assert "inertia_kgm2" in {t.table: t for t in f["robot"]}["[[joint]]"].keys
    rows = {t.table: t for t in f["experiment"]}
    assert rows["[[config]]"].keys["scheme"].required
    assert not rows["[[config]]"].keys["eta"].required
    assert rows["experiment file"].keys["config"].required
    assert "tuned" in rows["[[config]]"].keys["eta"].takes
    # The keys listed are the keys the reader takes: an unlisted one is refused, naming them all.
    listed = ", ".join(rows["[[config]]"].keys)
    bad = tmp_path / "e.toml"
    bad.write_text('[[config]]\ntable = 1\ngains = "high"\nscheme = "A"\nspeed = 2\n')
    p = subprocess.run([cli, "reproduce", "--dry-run", "--experiment", str(bad), "--out",
                        str(tmp_path / "o")],
                       capture_output=True, text=True)
    assert p.returncode != 0 and f"unknown key 'config.speed' ({listed})" in p.stderr, p.stderr


def test_the_table_the_model_and_the_registries():
    p = rct.params()
    assert p["sim.sample_time_s"].default == 0.001 and p["gains.kp"].width == 3
    assert "circle" in p["task.shape"].choices
    assert set(rct.schemes()) >= {"A", "B", "C", "feedforward", "uncompensated", "pid"}
    assert set(rct.signals()) == {"v", "vPD", "vP"}
    assert set(rct.integrators()) == set(rct.params()["integrator.method"].choices)
    assert {"adams", "rk4x2", "dopri"} <= set(rct.integrators())
    assert rct.version().startswith("rct ")
    m = rct.model([0.1, 0.7, -0.4], [0.3, -0.2, 0.5])
    assert np.allclose(m.D, m.D.T) and np.all(np.linalg.eigvalsh(m.D) > 0)
    with pytest.raises(ValueError, match="q: expected 3 numbers"):
        rct.model([0.1, 0.2], [0, 0, 0])


def test_model_is_the_command_lines(cli):
    out = subprocess.run([cli, "model", "--q", "0.1,0.7,-0.4", "--qd", "0.3,-0.2,0.5"],
                         check=True, capture_output=True, text=True).stdout.splitlines()
    v = dict(zip(out[0].split(","), map(float, out[1].split(","))))
    m = rct.model([0.1, 0.7, -0.4], [0.3, -0.2, 0.5])
    assert m.D[0, 1] == v["D12"] and m.G[1] == v["G2"] and m.Cqd[2] == v["Cqd3"]
    assert m.friction[0] == v["F1"] and m.x[2] == v["z"]


def test_a_robot_file_is_a_keyword_and_gives_the_built_in_arms_numbers(source_dir, tmp_path):
    import pathlib
    shipped = pathlib.Path(source_dir) / "robots" / "puma560-3.toml"
    a, b = rct.run(scheme="A"), rct.run(scheme="A", robot=shipped)
    assert (a.Ep, a.Ev, a.Ec) == (b.Ep, b.Ev, b.Ec)
    assert b.parameters["robot"] == str(shipped) and a.parameters["robot"] == "puma560-3"
    q = [0.1, 0.7, -0.4]
    assert (rct.model(q, robot=shipped).D == rct.model(q).D).all()
    bad = tmp_path / "arm.toml"
    bad.write_text(shipped.read_text().replace("mass_kg = 17.4", "mass_kg = -1"))
    with pytest.raises(ValueError, match=r"arm\.toml:\d+: joint\[2\]\.mass_kg: must be >= 0"):
        rct.run(robot=bad)
    with pytest.raises(ValueError, match="cannot read robot file"):
        rct.model(q, robot=tmp_path / "none.toml")


def test_model_takes_an_arm_of_any_joint_count(source_dir, cli):
    import pathlib
    six = pathlib.Path(source_dir) / "robots" / "puma560.toml"
    q = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
    m = rct.model(q, robot=six)
    assert m.D.shape == (6, 6) and m.G.shape == (6,) and np.all(np.linalg.eigvalsh(m.D) > 0)
    out = subprocess.run([cli, "model", "--robot", str(six), "--q", ",".join(map(str, q))],
                         check=True, capture_output=True, text=True).stdout.splitlines()
    v = dict(zip(out[0].split(","), map(float, out[1].split(","))))
    assert m.D[3, 5] == v["D46"] and m.G[4] == v["G5"] and m.x[2] == v["z"]
    with pytest.raises(ValueError, match="q: expected 6 numbers"):
        rct.model([0.1, 0.2, 0.3], robot=six)


def test_run_takes_an_arm_of_any_joint_count(source_dir, tmp_path):
    import pathlib
    six = pathlib.Path(source_dir) / "robots" / "puma560.toml"
    start = [0.3, -0.6, 2.6, 0, 0.4, 0]
    r = rct.run(scheme="B", robot=six, task__ik_start_rad=start, sim__cycles=1,
                sim__measure_cycle=1, timeseries=True)
    u = rct.run(robot=six, task__ik_start_rad=start, sim__cycles=1, sim__measure_cycle=1)
    assert r.status == "ok" and r.Ep < u.Ep / 100
    assert "q_6" in r.timeseries and "q_7" not in r.timeseries and "nn_12" in r.timeseries
    assert r.parameters["gains.kp"] == (625.0,) * 6
    assert r.parameters["task.ik_start_rad"] == tuple(float(x) for x in start)

    class Offset(rct.Compensator):
        def compensate(self, s):
            return rct.Compensation(phi_tau=np.full(len(s.q), 0.01))

    assert rct.run(robot=six, task__ik_start_rad=start, sim__cycles=1, sim__measure_cycle=1,
                   compensator=Offset()).status == "ok"

    class Short(rct.Compensator):
        def compensate(self, s):
            return rct.Compensation(phi_tau=[0.0, 0.0, 0.0])

    with pytest.raises(ValueError, match=r"Compensation\.phi_tau: expected 6 numbers"):
        rct.run(robot=six, task__ik_start_rad=start, compensator=Short())
    with pytest.raises(ValueError, match="sim.q0_offset_rad: 3 numbers for an arm of 6 joints"):
        rct.run(robot=six, task__ik_start_rad=start, sim__q0_offset_rad=[0.1, 0, 0])
    sweep = tmp_path / "mixed.csv"
    sweep.write_text("robot,gains.kp,Ep\npuma560-3,625,1\n%s,\"1,2,3,4,5,6\",2\n%s,50,3\n"
                     % (six, six))
    f = rct.read_sweep(sweep)
    assert list(f["gains.kp_6"][1:]) == [6, 50] and np.isnan(f["gains.kp_4"][0])
    assert list(f["gains.kp_3"]) == [625, 3, 50]
    empty = tmp_path / "empty.csv"
    empty.write_text("robot,gains.kp,Ep\n")
    assert {"gains.kp_1", "gains.kp_2", "gains.kp_3"} <= set(rct.read_sweep(empty).columns)
    elsewhere = tmp_path / "elsewhere.csv"
    elsewhere.write_text("robot,gains.kp,Ep\nnot/here.toml,625,1\n")
    with pytest.warns(UserWarning, match="not/here.toml"):
        assert "gains.kp_3" in rct.read_sweep(elsewhere).columns


def test_model_and_run_take_a_urdf(source_dir, tmp_path):
    import pathlib
    robots = pathlib.Path(source_dir) / "robots"
    q = [0.2, -0.3, 0.1, -1.5, 0.4, 1.2, 0.3]
    urdf, dh = rct.model(q, robot=robots / "panda.urdf"), rct.model(q, robot=robots / "panda.toml")
    assert np.abs(urdf.D - dh.D).max() < 1e-10 and np.abs(urdf.G - dh.G).max() < 1e-10
    r = rct.run(robot=robots / "puma560-3-urdf.toml", model__dynamics="rne", sim__cycles=1,
                sim__measure_cycle=1, task__ik_start_rad=[0.45, 0.86, -2.94])
    b = rct.run(model__dynamics="rne", sim__cycles=1, sim__measure_cycle=1)
    assert r.status == "ok" and abs(r.Ep - b.Ep) <= 1e-8 * b.Ep
    bad = tmp_path / "arm.urdf"
    bad.write_text((robots / "puma560-3.urdf").read_text().replace('"continuous"', '"prismatic"'))
    with pytest.raises(ValueError, match=r"arm\.urdf: not a URDF urdfdom reads: Joint \[joint1\] is of type PRISMATIC"):
        rct.model([0, 0, 0], robot=bad)


def test_a_path_file_is_a_task_shape_given_as_a_path(source_dir, tmp_path):
    import pathlib
    square = pathlib.Path(source_dir) / "paths" / "square.csv"
    r = rct.run(scheme="B", task__shape=square, sim__cycles=2)
    assert r.status == "ok" and r.parameters["task.shape"] == str(square)
    u = rct.run(scheme="uncompensated", params={"task.shape": str(square)}, sim__cycles=2)
    assert r.Ep < u.Ep / 10  # Scheme B learns the file's path as it learns the circle
    bad = tmp_path / "p.csv"
    bad.write_text("t,x,y,z\n0,0.6,0.1,0.1\n1,0.5,abc,0.2\n2,0.6,0.1,0.1\n")
    with pytest.raises(ValueError, match=r"task\.shape: .*p\.csv:3: y: 'abc' is not a finite"):
        rct.run(task__shape=bad)


def test_read_sweep_types_its_columns_and_expands_per_joint_keys(source_dir):
    f = rct.read_sweep(os.path.join(source_dir, "results", "sweeps", "sweep-gains.csv"))
    assert {"gains.kp_1", "gains.kp_2", "gains.kp_3"} <= set(f.columns)
    assert "gains.kp" not in f.columns
    assert f["gain_tuned"].dtype == bool and f["Ep"].dtype.kind == "f"
    assert f["sim.cycles"].dtype.kind == "i"
    assert f["gains.kp_1"].dtype.kind in "if" and f["diverged_at_s"].dtype.kind == "f"
    _, rows = read_csv(os.path.join(source_dir, "results", "sweeps", "sweep-gains.csv"))
    assert len(f) == len(rows)
    t = rct.read_table(os.path.join(source_dir, "results", "table1.csv"))
    assert "scheme" in t.columns and len(t) > 0


def test_the_command_line_example_runs(source_dir):
    out = subprocess.run([sys.executable, os.path.join(source_dir, "examples", "compare.py")],
                         check=True, capture_output=True, text=True,
                         env=dict(os.environ,
                                  PYTHONPATH=os.path.dirname(os.path.dirname(rct.__file__))))
    lines = out.stdout.splitlines()
    assert lines[0].split()[:3] == ["run", "Ep", "Ev"] and len(lines) == 5
    cxx, py = (float(next(l for l in lines if l.startswith(n)).split()[2]) for n in
               ("pid (C++)", "pid (Python)"))
    assert py == cxx  # as printed (4 digits); the exact comparison is the test above


def test_a_config_file_reads_as_rct_run_config_reads_it(cli, empty_cwd):
    with open("exp.toml", "w") as f:
        f.write('scheme = "C"\nsignal = "v"\n[sim]\ncycles = 2\n[integrator]\nmethod = "rk4"\n')
    subprocess.run([cli, "run", "--config", "exp.toml", "--gains", "low", "--out", "out"],
                   check=True, capture_output=True)
    header, rows = read_csv("out/metrics.csv")
    r = rct.run(config="exp.toml", gains="low")
    assert r.parameters["scheme"] == "C" and r.parameters["signal"] == "v" and r.status == "ok"
    assert r.Ep == float(dict(zip(header, rows[0]))["Ep"])
    with pytest.raises(ValueError, match="sim.cycles: must be at least 1"):  # as rct run says
        with open("bad.toml", "w") as f:
            f.write("[sim]\ncycles = -1\n")
        rct.run(config="bad.toml")


def test_cmake_install_puts_an_importable_package_under_the_prefix(empty_cwd):
    build = os.environ["RCT_BUILD_DIR"]
    subprocess.run(["cmake", "--install", build, "--prefix", str(empty_cwd / "prefix"),
                    "--component", "python"], check=True, capture_output=True)
    site = empty_cwd / "prefix" / "lib" / ("python%d.%d" % sys.version_info[:2]) / "dist-packages"
    out = subprocess.run([sys.executable, "-c", "import rct; print(rct.__file__, rct.run().status)"],
                         check=True, capture_output=True, text=True,
                         env=dict(os.environ, PYTHONPATH=str(site))).stdout
    assert out.startswith(str(site)) and out.split()[1] == "ok"
