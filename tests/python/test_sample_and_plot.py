# What a Python compensator sees beyond the reference and the measurements (the nominal model, the
# torque applied), its outputs in the time series, and Result.plot: each against an independent
# truth (rct.model, the time series the loop recorded, the run's own columns).
import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

import rct

ONE_CYCLE = {"sim.cycles": 1, "sim.measure_cycle": 1}
PERFECT_NOMINAL = {"model_error.mass_scale": 1, "model_error.inertia_scale": 1,
                   "model_error.friction_modelled": True}


class Probe(rct.Compensator):
    """Keeps what each compensate() saw and returns a torque on odd samples (None on even ones)."""

    def __init__(self):
        self.seen = []

    def compensate(self, s):
        u = s.qddot_des + s.kd * s.edot + s.kp * s.e  # the law's u without phi_a, phi_d, phi_q
        self.seen.append(dict(k=s.k, q=s.q.copy(), qdot=s.qdot.copy(), D=s.D_hat.copy(),
                              h=s.h_hat.copy(), f=s.f_hat.copy(), applied=s.tau_applied.copy(),
                              u=u))
        if s.k % 2:
            return rct.Compensation(phi_tau=[0.1 * np.sin(s.t), -0.05, 0.02 * s.k % 1.0])
        return None


def column(ts, name, k, joints=3):
    return np.array([ts["%s_%d" % (name, j)][k] for j in range(1, joints + 1)])


def test_the_sample_holds_the_nominal_model_at_the_measured_state():
    # With a perfect nominal model (masses, inertias, friction as the plant's), D_hat, h_hat, f_hat
    # are rct.model's terms at the state the sample measured. The measurement is noisy, so that
    # terms taken at the true state (the time series' q) would not match.
    p = Probe()
    ts = rct.run(compensator=p, timeseries=True,
                 params=dict(ONE_CYCLE, **PERFECT_NOMINAL, **{"sensing.q_noise_rad": 2e-3})
                 ).timeseries
    for s in p.seen[1::101]:
        m = rct.model(s["q"], s["qdot"])
        assert np.allclose(s["D"], m.D, rtol=1e-12, atol=1e-12)
        assert np.allclose(s["h"], m.Cqd + m.G, rtol=1e-12, atol=1e-12)
        assert np.allclose(s["f"], m.friction, rtol=1e-12, atol=1e-12)
        assert np.array_equal(s["D"], s["D"].T) and np.all(np.linalg.eigvalsh(s["D"]) > 0)
        true_q = column(ts, "q", s["k"])
        assert np.abs(true_q - s["q"]).max() > 1e-4  # measured, not true
        assert not np.allclose(rct.model(true_q, s["qdot"]).D, s["D"], rtol=1e-9, atol=1e-12)
    # The default nominal model is the imperfect one (0.8 of the masses and inertias, no friction).
    p = Probe()
    rct.run(compensator=p, params=ONE_CYCLE)
    s = p.seen[500]
    m = rct.model(s["q"], s["qdot"])
    assert not np.allclose(s["D"], m.D, rtol=1e-3) and np.all(s["f"] == 0)


def applied_over(ts, k, delay=0, limit=None):
    """The torque the actuator applies over sample k by its definition (servo/actuator.hpp): the
    law's torque of sample k - delay (the first one's until that exists), clamped to +-limit."""
    tau = column(ts, "tau", max(k - delay, 0))
    return tau if limit is None else np.clip(tau, -limit, limit)


@pytest.mark.parametrize("delay,limit", [(0, None), (2, None), (0, 2.0), (1, 2.0)],
                         ids=["ideal", "delayed", "saturated", "both"])
def test_the_law_is_the_samples_terms_and_tau_applied_is_the_last_samples(delay, limit):
    # tau = D_hat u + h_hat + f_hat + phi_tau, recomputed from the Sample against the torque the
    # loop recorded; tau_applied against the actuator's definition (the law's torque `delay`
    # samples earlier, clamped), one sample back.
    keys = {"servo.delay_samples": delay}
    if limit is not None:
        keys.update({"servo.saturate": True, "servo.torque_limit_nm": "%g,%g,%g" % ((limit,) * 3)})
    p = Probe()
    ts = rct.run(compensator=p, timeseries=True, params=dict(ONE_CYCLE, **keys)).timeseries
    assert len(p.seen) == len(ts["t"]) - 1  # no torque at the last sample
    assert np.all(p.seen[0]["applied"] == 0)
    clamped = 0
    for s in p.seen[1:]:
        k = s["k"]
        phi = column(ts, "phi_tau", k)
        tau = s["D"] @ s["u"] + s["h"] + s["f"] + phi
        assert np.allclose(tau, column(ts, "tau", k), rtol=1e-12, atol=1e-12), k
        assert np.array_equal(s["applied"], applied_over(ts, k - 1, delay, limit)), k
        clamped += limit is not None and bool(np.any(np.abs(column(ts, "tau", k - 1)) > limit))
    assert (clamped > 0) == (limit is not None)  # the limit is met, so the clamp is exercised


class ResetProbe(rct.Compensator):
    def __init__(self):
        self.learnt, self.compensated = {}, {}

    def learn(self, s):
        self.learnt[s.k] = (s.reset, s.q.copy())

    def compensate(self, s):
        self.compensated[s.k] = (s.reset, s.q.copy(), s.eddot.copy(), s.tau_applied.copy())


def test_a_sample_says_when_the_arm_was_just_reset():
    # Three cycles with the arm put back at its start after each: compensate at k = N and 2N sees
    # the start state (reset True, eddot zero); learn at the same sample saw the motion before it.
    p = ResetProbe()
    ts = rct.run(compensator=p, timeseries=True,
                 params={"sim.cycles": 3, "sim.measure_cycle": 3, "sim.reset_each_cycle": True,
                         "sim.sample_time_s": 4e-3, "integrator.method": "rk4"}).timeseries
    n = 1000
    assert [k for k, v in p.compensated.items() if v[0]] == [n, 2 * n]
    assert not any(v[0] for v in p.learnt.values())
    start = p.compensated[0][1]
    for k in (n, 2 * n):
        reset, q, eddot, applied = p.compensated[k]
        assert np.array_equal(q, start) and np.all(eddot == 0)
        assert np.array_equal(p.learnt[k][1], column(ts, "q", k))  # before the reset, as recorded
        assert not np.allclose(p.learnt[k][1], start, atol=1e-6)
        assert np.array_equal(applied, column(ts, "tau_applied", k - 1))  # the motion's before
    # Without resets no sample is one.
    p = ResetProbe()
    rct.run(compensator=p, params={"sim.cycles": 2, "sim.sample_time_s": 4e-3,
                                   "integrator.method": "rk4"})
    assert not any(v[0] for v in p.compensated.values())


def test_a_compensators_outputs_are_columns_of_the_time_series():
    p = Probe()
    ts = rct.run(compensator=p, timeseries=True, params=ONE_CYCLE).timeseries
    names = [c for c in ts if c.startswith("phi_")]
    assert names == ["phi_%s_%d" % (f, j) for f in ("a", "d", "q", "tau") for j in (1, 2, 3)]
    assert not any(c.startswith("nn_") for c in ts)
    for k in (1, 2, 3, 999, 2001):
        t = ts["t"][k]
        want = [0.1 * np.sin(t), -0.05, 0.02 * k % 1.0] if k % 2 else [0.0, 0.0, 0.0]
        assert np.array_equal(column(ts, "phi_tau", k), np.array(want)), k
        for f in ("a", "d", "q"):
            assert np.all(column(ts, "phi_" + f, k) == 0)
    assert np.all(np.isnan(column(ts, "phi_tau", len(ts["t"]) - 1)))  # no output at the last one
    # A C++ network scheme's columns are its outputs, as the command line writes them.
    net = rct.run(scheme="B", timeseries=True, params=ONE_CYCLE).timeseries
    assert "nn_1" in net and not any(c.startswith("phi_") for c in net)


def test_plot_draws_the_runs_own_series():
    r = rct.run(scheme="B", gains="low", timeseries=True, sim__cycles=2)
    fig = r.plot()
    err, path, curve = fig.axes
    ts = r.timeseries
    for j, line in enumerate(err.lines, start=1):
        assert np.array_equal(line.get_xdata(), ts["t"])
        assert np.array_equal(line.get_ydata(), 1e3 * (ts["q_des_%d" % j] - ts["q_%d" % j]))
    assert len(err.lines) == 3
    # The paper's circle lies in a plane of constant z: the path is drawn in x, y.
    reference, end_point = path.lines
    assert np.array_equal(reference.get_xdata(), ts["x_des"])
    assert np.array_equal(reference.get_ydata(), ts["y_des"])
    assert np.array_equal(end_point.get_xdata(), ts["x"])
    assert np.array_equal(end_point.get_ydata(), ts["y"])
    assert np.array_equal(curve.lines[0].get_ydata(), r.cycle_Ep)
    assert [t.get_text() for t in fig.texts] == ["B, low gains"]  # the suptitle
    # Without a time series: the per-cycle measures; a diverged run says when in its title.
    d = rct.run(scheme="A", gains="high", eta=0.5, params={"sim.cycles": 2})
    fig = d.plot()
    assert len(fig.axes) == 1 and "diverged at t = %.4g s" % d.diverged_at_s in \
        fig.texts[0].get_text()
    assert "no cycle completed" in [t.get_text() for t in fig.axes[0].texts]
    ok = rct.run(scheme="B", params={"sim.cycles": 2})
    ax = ok.plot().axes[0]
    assert [line.get_label() for line in ax.lines] == ["E_p", "E_v"]
    assert np.array_equal(ax.lines[1].get_ydata(), ok.cycle_Ev)
