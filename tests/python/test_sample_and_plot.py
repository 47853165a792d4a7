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
    # With a perfect nominal model (masses, inertias, friction as the plant's) and ideal sensing,
    # D_hat, h_hat, f_hat are the plant's terms at the true state: rct.model's.
    p = Probe()
    rct.run(compensator=p, params=dict(ONE_CYCLE, **PERFECT_NOMINAL))
    for s in p.seen[::101]:
        m = rct.model(s["q"], s["qdot"])
        assert np.allclose(s["D"], m.D, rtol=1e-12, atol=1e-12)
        assert np.allclose(s["h"], m.Cqd + m.G, rtol=1e-12, atol=1e-12)
        assert np.allclose(s["f"], m.friction, rtol=1e-12, atol=1e-12)
        assert np.array_equal(s["D"], s["D"].T) and np.all(np.linalg.eigvalsh(s["D"]) > 0)
    # The default nominal model is the imperfect one (0.8 of the masses and inertias, no friction).
    p = Probe()
    rct.run(compensator=p, params=ONE_CYCLE)
    s = p.seen[500]
    m = rct.model(s["q"], s["qdot"])
    assert not np.allclose(s["D"], m.D, rtol=1e-3) and np.all(s["f"] == 0)


@pytest.mark.parametrize("keys", [{}, {"servo.delay_samples": 2},
                                  {"servo.saturate": True, "servo.torque_limit_nm": "2,2,2"}],
                         ids=["ideal", "delayed", "saturated"])
def test_the_law_is_the_samples_terms_and_tau_applied_is_the_last_samples(keys):
    # tau = D_hat u + h_hat + f_hat + phi_tau, recomputed from the Sample against the torque the
    # loop recorded; tau_applied against the time series' applied torque one sample earlier.
    p = Probe()
    r = rct.run(compensator=p, timeseries=True, params=dict(ONE_CYCLE, **keys))
    ts = r.timeseries
    assert len(p.seen) == len(ts["t"]) - 1  # no torque at the last sample
    assert np.all(p.seen[0]["applied"] == 0)
    differs = 0
    for s in p.seen[1:]:
        k = s["k"]
        phi = column(ts, "phi_tau", k)
        tau = s["D"] @ s["u"] + s["h"] + s["f"] + phi
        assert np.allclose(tau, column(ts, "tau", k), rtol=1e-12, atol=1e-12), k
        assert np.array_equal(s["applied"], column(ts, "tau_applied", k - 1)), k
        differs += not np.array_equal(column(ts, "tau_applied", k - 1), column(ts, "tau", k - 1))
    assert (differs > 0) == bool(keys)  # the delayed and saturated runs do apply another torque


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
    assert fig._suptitle.get_text() == "B, low gains"
    # Without a time series: the per-cycle measures; a diverged run says when in its title.
    d = rct.run(scheme="A", gains="high", eta=0.5, params={"sim.cycles": 2})
    fig = d.plot()
    assert len(fig.axes) == 1 and "diverged at t = %.4g s" % d.diverged_at_s in \
        fig._suptitle.get_text()
    assert "no cycle completed" in [t.get_text() for t in fig.axes[0].texts]
    ok = rct.run(scheme="B", params={"sim.cycles": 2})
    ax = ok.plot().axes[0]
    assert [line.get_label() for line in ax.lines] == ["E_p", "E_v"]
    assert np.array_equal(ax.lines[1].get_ydata(), ok.cycle_Ev)
