"""rct-bench from Python: the harness's C++ core (plant, loop, schemes, tuner), bound.

The C++ core is the one implementation: ``rct.run`` goes through the same parameter table as
``rct run --set key=value`` and the same loop, so its measures are bit-identical to the command's.
A compensator written in Python (a subclass of ``rct.Compensator``) runs in that loop too.

    >>> import rct
    >>> r = rct.run(scheme="B", gains="high")
    >>> r.Ep, r.status
"""

from __future__ import annotations

import copy
import csv
import difflib
import functools
import itertools
import math
import os
import re
import warnings
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from . import _rct
from ._rct import ConfigError, Sample

__all__ = [
    "Compensation",
    "Compensator",
    "ConfigError",
    "Model",
    "Parameter",
    "Result",
    "Sample",
    "Tuned",
    "integrators",
    "file_formats",
    "FileTable",
    "FileKey",
    "model",
    "params",
    "read_sweep",
    "read_table",
    "run",
    "run_many",
    "schemes",
    "signals",
    "tune",
    "version",
]


__version__ = _rct.version().split()[1]  # "0.1.0", from the build's version line


def version() -> str:
    """The build: "rct 0.1.0 (commit ...; SUNDIALS ..., NLopt ..., Eigen ...)"."""
    return _rct.version()


@dataclass(frozen=True)
class Parameter:
    """One key of the parameter table (``rct params``)."""

    key: str
    default: Any
    description: str
    choices: Tuple[str, ...]
    width: int  # 3 for an x, y, z triple or a per-joint key (its default: three joints)
    per_joint: bool = False  # one number per joint of the robot (or one for every joint)


def params() -> Dict[str, Parameter]:
    """Every parameter key, in result-column order: its default, description and choices."""
    return {
        p["key"]: Parameter(
            p["key"], p["default"], p["description"], tuple(p["choices"]), p["width"], p["per_joint"]
        )
        for p in _rct.parameters()
    }


def schemes() -> Dict[str, str]:
    """The registered schemes: name -> description."""
    return dict(_rct.schemes())


def signals() -> Dict[str, str]:
    """The registered training signals: name -> description."""
    return dict(_rct.signals())


def integrators() -> Dict[str, str]:
    """The registered integration methods (the values of integrator.method): name -> description."""
    return dict(_rct.integrators())


@dataclass(frozen=True)
class FileKey:
    """One key of a file's table: the value it takes, what it means, whether it must be given."""

    takes: str
    meaning: str
    required: bool


@dataclass(frozen=True)
class FileTable:
    """One table of a file format ("experiment file", "[[config]]") and its keys, in order."""

    table: str
    about: str
    keys: Dict[str, FileKey]


def file_formats() -> Dict[str, List[FileTable]]:
    """Every file format rct reads ("experiment", "sweep", "calibration") -> its tables, each with
    its keys, from the declarations the readers read through (`rct formats`)."""
    return {
        name: [
            FileTable(table, about, {k: FileKey(t, m, r) for k, t, m, r in keys})
            for table, about, keys in tables
        ]
        for name, tables in _rct.file_formats()
    }


@dataclass(frozen=True)
class Model:
    """The plant's dynamics terms at one state: D(q) q'' + C(q, q') q' + G(q) + F(q') = tau."""

    D: np.ndarray  # N x N inertia matrix (N joints)
    Cqd: np.ndarray  # Coriolis and centrifugal torque C(q, q') q'
    G: np.ndarray  # gravity torque
    friction: np.ndarray  # friction torque F(q')
    x: np.ndarray  # end point in the base frame [m]


def model(q: Sequence[float], qd: Optional[Sequence[float]] = None, *,
          motor_inertia: bool = True, friction: bool = True,
          robot: "str | os.PathLike[str]" = "puma560-3") -> Model:
    """An arm's dynamics terms at joint angles q [rad] and rates qd [rad/s] (``rct model``; qd
    None: at rest): ``robot`` is the built-in "puma560-3" (the PUMA 560's first three links) or
    the path of a robot file or a URDF (``.urdf``), of 2 to 7 joints, and q and qd have one number
    per joint. Raises ValueError for a file it refuses (the CLI's message) or a q of another
    length."""
    d = _rct.model(q, qd, motor_inertia, friction, _text("robot", robot))
    return Model(d["D"], d["Cqd"], d["G"], d["F"], d["x"])


class Compensation:
    """What a compensator adds (RCT, eq. 6): to the reference's acceleration (phi_a), velocity
    (phi_d) and position (phi_q), or to the torque (phi_tau). Each is one number per joint of the
    run's arm (3 on the built-in one); None is zero."""

    __slots__ = ("phi_a", "phi_d", "phi_q", "phi_tau")

    def __init__(self, phi_a=None, phi_d=None, phi_q=None, phi_tau=None):
        self.phi_a = None if phi_a is None else _rct.validate_joint_vector(phi_a, "Compensation.phi_a")
        self.phi_d = None if phi_d is None else _rct.validate_joint_vector(phi_d, "Compensation.phi_d")
        self.phi_q = None if phi_q is None else _rct.validate_joint_vector(phi_q, "Compensation.phi_q")
        self.phi_tau = (None if phi_tau is None
                        else _rct.validate_joint_vector(phi_tau, "Compensation.phi_tau"))

    def __repr__(self) -> str:
        parts = ["%s=%s" % (n, getattr(self, n).tolist()) for n in self.__slots__
                 if getattr(self, n) is not None]
        return "Compensation(%s)" % ", ".join(parts)


class Compensator:
    """Base class of a compensator written in Python.

    The loop calls, at every sample k: ``learn(sample)`` (from k = 1 on), then
    ``compensate(sample)`` (up to the last sample but one), with the same sample: the reference
    (q_des, qdot_des, qddot_des), the measured state (q, qdot), the tracking error of those
    measurements (e, edot, eddot) and the gains (kp, kd), as numpy arrays, and k, t, T, the
    path's period and the index within the cycle (k_cycle). A law that
    learns from what its previous output produced does it in learn; a law whose update is part of
    this sample's output does it in compensate.

    ``run`` and ``tune`` take the class (or any factory) or an instance. A class is called for
    every run. An instance runs as it is once; run again, it is ``reset()`` first if its class
    defines reset, and refused otherwise (its state would carry over). ``tune`` runs a deep copy of
    an instance for every candidate, the instance itself untouched.
    """

    def reset(self) -> None:
        """Returns the compensator to its state before any run. Define it to run one instance
        more than once: ``run`` calls it before every run of the instance after the first (and
        ``tune`` on each copy of an instance that has run). The base does nothing."""

    def learn(self, sample: Sample) -> None:
        """Learns from what the previous sample's compensation produced (default: nothing)."""

    def compensate(self, sample: Sample) -> Optional[Compensation]:
        """The compensation applied over this sample; None adds nothing."""
        return None


@dataclass
class Result:
    """One run: the measures of its measured cycle (in the configuration's reading), its status,
    every measure variant, the resolved parameters, and (when asked) its time series."""

    Ep: float
    Ev: float
    Ec: float
    status: str  # "ok" or "diverged"
    diverged_at_s: Optional[float]  # None when it did not diverge
    message: str  # why it diverged ("" otherwise)
    measures: Dict[str, Any]  # every column of metrics.csv before the parameters
    parameters: Dict[str, Any]  # every parameter key, typed
    cycle_Ep: np.ndarray  # E_p of every cycle (NaN after a divergence)
    cycle_Ev: np.ndarray
    timeseries: Optional[Dict[str, np.ndarray]] = None  # timeseries.csv's columns, every sample

    @property
    def diverged(self) -> bool:
        """True when the run ended early (status "diverged"): see diverged_at_s and message."""
        return self.status == "diverged"

    def to_pandas(self):
        """The time series as a DataFrame (one row per sample) when collected, else one row of
        measures and parameters (metrics.csv) typed as ``read_sweep`` types a sweep's rows: a
        three-valued or per-joint key as columns key_1 ... key_N, a measure that does not apply
        (diverged_at_s of a run that did not diverge) NaN. Needs pandas (Debian: python3-pandas)."""
        import pandas as pd

        if self.timeseries is not None:
            return pd.DataFrame(self.timeseries)
        row: Dict[str, Any] = {k: (math.nan if v is None else v) for k, v in self.measures.items()}
        for k, v in self.parameters.items():
            if isinstance(v, tuple):
                row.update({"%s_%d" % (k, j + 1): x for j, x in enumerate(v)})
            else:
                row[k] = v
        return pd.DataFrame([row])

    def plot(self, fig=None):
        """The run at a glance, as a matplotlib Figure (``fig``: one to draw into, else a new one).
        With a time series (``timeseries=True``): each joint's error q_d - q [mrad] over time,
        the end point's path against the reference's, in the plane of the two base axes the
        reference spans most, and E_p per cycle; without one, E_p and E_v per cycle. A diverged
        run says where in its title. Needs matplotlib (Debian: python3-matplotlib)."""
        import matplotlib.pyplot as plt
        from matplotlib.ticker import MaxNLocator

        def per_cycle(ax, series):
            for values, style, label in series:
                if np.isfinite(values).any():
                    ax.semilogy(cycles, values, style, label=label)
            if not any(np.isfinite(v).any() for v, _, _ in series):
                ax.text(0.5, 0.5, "no cycle completed", ha="center", va="center",
                        transform=ax.transAxes)
            ax.set_xlabel("cycle")
            ax.xaxis.set_major_locator(MaxNLocator(integer=True))

        if fig is None:
            fig = plt.figure(figsize=(12, 3.6) if self.timeseries is not None else (6, 3.6))
        ts = self.timeseries
        cycles = np.arange(1, len(self.cycle_Ep) + 1)
        if ts is None:
            ax = fig.add_subplot(1, 1, 1)
            per_cycle(ax, [(self.cycle_Ep, "o-", "E_p"), (self.cycle_Ev, "s--", "E_v")])
            if ax.lines:
                ax.legend()
        else:
            joints = sum(1 for c in ts if c.startswith("q_des_"))
            err, path, curve = fig.subplots(1, 3)
            for j in range(1, joints + 1):
                err.plot(ts["t"], 1e3 * (ts["q_des_%d" % j] - ts["q_%d" % j]), label="joint %d" % j)
            err.set_xlabel("t [s]")
            err.set_ylabel("q_d - q [mrad]")
            err.legend()
            spans = [np.nanmax(ts[a + "_des"]) - np.nanmin(ts[a + "_des"]) for a in "xyz"]
            a, b = sorted(sorted(range(3), key=lambda i: -spans[i])[:2])
            path.plot(ts["xyz"[a] + "_des"], ts["xyz"[b] + "_des"], color="0.6", lw=4,
                      label="reference")
            path.plot(ts["xyz"[a]], ts["xyz"[b]], color="C3", lw=1, label="end point")
            path.set_xlabel("%s [m]" % "xyz"[a])
            path.set_ylabel("%s [m]" % "xyz"[b])
            path.set_aspect("equal", adjustable="datalim")
            path.legend()
            per_cycle(curve, [(self.cycle_Ep, "o-", "E_p")])
            curve.set_ylabel("E_p")
        title = "%s, %s gains" % (self.parameters.get("scheme"), self.parameters.get("gains.set"))
        if self.diverged:
            title += ": diverged at t = %.4g s" % self.diverged_at_s
        fig.suptitle(title)
        fig.tight_layout()
        return fig

    def __repr__(self) -> str:
        return "Result(Ep=%.4g, Ev=%.4g, Ec=%.4g, status=%r, scheme=%r)" % (
            self.Ep, self.Ev, self.Ec, self.status, self.parameters.get("scheme"))


def _result(d: dict, scheme_name: Optional[str] = None) -> Result:
    m = d["measures"]
    parameters = d["parameters"]
    if scheme_name is not None:
        parameters = dict(parameters, scheme=scheme_name)
    return Result(m["Ep"], m["Ev"], m["Ec"], m["status"], m["diverged_at_s"], d["message"], m,
                  parameters, np.asarray(d["cycle_Ep"]), np.asarray(d["cycle_Ev"]),
                  d["timeseries"])


# The parameters whose value may name a file, and so may be given as a path object.
_PATH_KEYS = ("robot", "task.shape")


def _number_text(x: float) -> str:
    """A float as parameter text: a whole one as an integer (3.0, what numpy's linspace gives,
    is the count 3 for an integer key and the same double for any other), else the shortest text
    that reads back to the same double."""
    negative_zero = x == 0 and math.copysign(1.0, x) < 0
    if x.is_integer() and abs(x) < 2.0 ** 53 and not negative_zero:
        return str(int(x))
    return repr(x)


@functools.lru_cache(maxsize=1)
def _param_keys() -> Tuple[str, ...]:
    return tuple(p["key"] for p in _rct.parameters())


def _unknown_key(key: str, extra: Sequence[str] = ()) -> ValueError:
    """An unknown parameter key, with the nearest known ones: another call's keyword by its name,
    the keys it is the group of ("gains": gains.set, gains.kp, gains.kd), else the closest key or
    keyword of the call."""
    if key in _ALL_KEYWORDS and key not in extra:
        return ValueError("unknown parameter '%s' (%s= is %s argument, not this call's)"
                          % (key, key, _ALL_KEYWORDS[key]))
    group = [k for k in _param_keys() if k.startswith(key + ".")]
    near = group[:3] or difflib.get_close_matches(key, list(_param_keys()) + list(extra), n=1,
                                                  cutoff=0.6)
    if near:
        names = ["'%s'" % k for k in near]
        hint = " (did you mean %s?)" % (names[0] if len(names) == 1 else
                                        ", ".join(names[:-1]) + " or " + names[-1])
    else:
        hint = " (see rct.params())"
    return ValueError("unknown parameter '%s'%s" % (key, hint))


def _text(key: str, v: Any) -> str:
    """A Python value as parameter text (what ``--set key=value`` takes)."""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return _number_text(float(v))
    if isinstance(v, str):
        return v
    if isinstance(v, os.PathLike) and key in _PATH_KEYS:  # robot=pathlib.Path("robots/x.toml")
        return os.fsdecode(v)
    if isinstance(v, (list, tuple, np.ndarray)) and all(
            isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool)
            for x in v):
        return ",".join(_number_text(float(x)) for x in v)
    raise TypeError("%s: expected a number, a bool, a string or a list of numbers, not %s"
                    % (key, type(v).__name__))


# Each call's keyword arguments, suggested for a misspelt one passed as a key.
_RUN_KEYWORDS = ("scheme", "signal", "gains", "eta", "config", "timeseries", "params",
                 "compensator")
_TUNE_KEYWORDS = ("scheme", "signal", "gains", "config", "params", "lo", "hi", "tuner",
                  "compensator", "attribute")
_ALL_KEYWORDS = {"lo": "tune's and sweep's", "hi": "tune's and sweep's", "tuner": "tune's and "
                 "sweep's", "attribute": "tune's", "config": "run's, run_many's and sweep's",
                 "jobs": "run_many's and sweep's", "timeseries": "run's and a run_many entry's",
                 "eta": "run's, a run_many or sweep entry's"}


def _pairs(scheme, signal, gains, eta, params_, keys, python: Optional[str] = None,
           keywords: Sequence[str] = _RUN_KEYWORDS) -> List[Tuple[str, str]]:
    pairs: List[Tuple[str, str]] = []
    for name, v in (("scheme", scheme), ("signal", signal), ("gains", gains)):
        if v is not None and not isinstance(v, str):
            raise TypeError("%s: expected a name (str), not %s" % (name, type(v).__name__))
    for key, v in (("scheme", scheme), ("signal", signal), ("gains.set", gains),
                   ("learning.eta", eta)):
        if v is not None:
            pairs.append((key, _text(key, v)))
    if params_ is not None and not isinstance(params_, Mapping):
        raise TypeError("params: expected a mapping of dotted keys to values "
                        "({\"learning.eta\": 1e-3}), not %s" % type(params_).__name__)
    known = _param_keys()
    for k, v in (params_ or {}).items():
        if k not in known:
            raise _unknown_key(k)
        pairs.append((k, _text(k, v)))
    for k, v in keys.items():  # sim__cycles=4 is "sim.cycles"
        key = k.replace("__", ".")
        if key not in known:
            raise _unknown_key(key, keywords)
        pairs.append((key, _text(key, v)))
    # A Python compensator's result names its scheme "python:Name": its parameters rerun it with
    # that compensator (the scheme dropped), and say so without one.
    for k, v in list(pairs):
        if k == "scheme" and v.startswith("python:"):
            if python is None or v != "python:" + python:
                raise ValueError(
                    "scheme '%s' is a Python compensator's: rerun it with compensator=%s (its "
                    "class or an instance of it)" % (v, v[len("python:"):]))
            pairs.remove((k, v))
    # A registry name the table would refuse as a bad value is a KeyError here, naming the valid.
    for key, registry, kind in (("scheme", schemes, "scheme"),
                                ("signal", signals, "training signal")):
        names = registry()
        for k, v in pairs:
            if k == key and v not in names:
                raise KeyError("unknown %s '%s'%s; valid: %s"
                               % (kind, v, _did_you_mean(v, names), ", ".join(names)))
    return pairs


def _did_you_mean(word: str, names: Iterable[str]) -> str:
    """" (did you mean 'B'?)" for the name nearest to word (case aside first), or ""."""
    names = list(names)
    near = [n for n in names if n.lower() == word.lower()] or difflib.get_close_matches(
        word, names, n=1, cutoff=0.5)
    return " (did you mean '%s'?)" % near[0] if near else ""


# The module's refusals of a name among listed ones: a key's choices, a tuner setting, a tuner
# setting's words; each the refused word and the list.
_REFUSED_NAME = (
    (re.compile(r"'([^']*)' is not one of: (.*)$"), lambda names: names.split(", ")),
    (re.compile(r"unknown setting '([^']*)' \((.*)\)$"), lambda names: names.split(", ")),
    (re.compile(r"'([^']*)': expected (\"[^\"]*\"(?:, \"[^\"]*\")*(?: or \"[^\"]*\")?)$"),
     lambda names: re.findall(r'"([^"]*)"', names)),
)


def _suggesting(text: str) -> str:
    """A message refusing a name that is not one of those it lists, with the nearest of them."""
    for pattern, names in _REFUSED_NAME:
        m = pattern.search(text)
        if m:
            return text + _did_you_mean(m.group(1), names(m.group(2)))
    return text


def _registry_errors(f: Callable[..., Any], *args: Any) -> Any:
    """Calls the module: an unknown scheme or signal that only the C++ side saw (from a config
    file) is the KeyError every other route gives; a value that is not one of its key's choices
    names the nearest."""
    try:
        return f(*args)
    except ValueError as e:  # ConfigError too
        text = str(e)
        if "unknown scheme '" in text or "unknown training signal '" in text:
            raise KeyError(text) from None
        if _suggesting(text) != text:
            raise type(e)(_suggesting(text)) from None
        raise


def _flag(name: str, v: Any) -> bool:
    if not isinstance(v, (bool, np.bool_)):
        raise TypeError("%s: expected True or False, not %s" % (name, type(v).__name__))
    return bool(v)


def _config(config) -> Optional[str]:
    return None if config is None else str(config)


def _defines_reset(c: Compensator) -> bool:
    return type(c).reset is not Compensator.reset


def _made(factory: Callable[[], Any]) -> Compensator:
    c = factory()
    if not isinstance(c, Compensator):
        raise TypeError("compensator: %s() gave %s, not an rct.Compensator"
                        % (getattr(factory, "__name__", "the factory"), type(c).__name__))
    return c


def _reset_if_ran(c: Compensator) -> None:
    """An instance that has run is reset, or refused when its class defines no reset()."""
    if getattr(c, "_rct_ran", False):
        if not _defines_reset(c):
            raise ValueError(
                "compensator: this %s instance has run already and its state would carry over: "
                "pass the class (a fresh one each run) or a new instance, or define reset()"
                % type(c).__name__)
        c.reset()


def _for_run(compensator: Any) -> Compensator:
    """The instance a run uses: a class or factory's new one, or the instance itself (reset when it
    has run before, refused when it cannot be). It is marked as run once its run starts."""
    if isinstance(compensator, Compensator):
        _reset_if_ran(compensator)
        return compensator
    if callable(compensator):
        return _made(compensator)
    raise TypeError("compensator: expected an rct.Compensator, its class or a factory, not %s"
                    % type(compensator).__name__)


def _copy_of(c: Compensator) -> Compensator:
    try:
        d = copy.deepcopy(c)
    except Exception as e:
        raise TypeError("compensator: tune deep-copies an instance for every candidate, and this "
                        "%s instance cannot be copied (%s): pass its class or a factory"
                        % (type(c).__name__, e)) from None
    _reset_if_ran(d)
    return d


def _factory(compensator: Any) -> Callable[[], Compensator]:
    """What tune calls for every candidate: the class or factory, or a deep copy of an instance
    (reset first when the instance has run; checked once here, before any run)."""
    if isinstance(compensator, Compensator):
        _copy_of(compensator)
        return lambda: _copy_of(compensator)
    if callable(compensator):
        return lambda: _made(compensator)
    raise TypeError("compensator: expected an rct.Compensator, its class or a factory, not %s"
                    % type(compensator).__name__)


def _compensator_name(compensator: Any) -> str:
    if isinstance(compensator, Compensator):
        return type(compensator).__name__
    f = getattr(compensator, "func", compensator)  # functools.partial(Class, ...)
    return getattr(f, "__name__", type(f).__name__)


def _python_scheme(name: str, pairs) -> str:
    """The loop's scheme under a Python compensator (uncompensated: it adds nothing of its own),
    and the name results report for it."""
    for k, v in pairs:
        if k == "scheme" and v != "uncompensated":
            raise ValueError("compensator= replaces the scheme: leave scheme unset (not %r)" % v)
    pairs.append(("scheme", "uncompensated"))
    return "python:" + name


def run(scheme: Optional[str] = None, signal: Optional[str] = None,
        gains: Optional[str] = None, eta: Optional[float] = None, *, config=None,
        timeseries: bool = False, params: Optional[Mapping[str, Any]] = None,
        compensator: Any = None, **keys) -> Result:
    """One closed-loop run (``rct run``).

    scheme, signal, gains ("high"/"low"), eta: the common keys; ``params`` any others by their
    dotted key (``{"sim.sample_time_s": 2e-3}``), or as keywords with ``__`` for the dot
    (``sim__cycles=4``); ``config``: an experiment file whose keys come first. ``compensator``: a
    Python ``rct.Compensator`` run in place of a scheme: its class (or a factory), called for the
    run, or an instance (see ``Compensator`` for running one twice). ``timeseries``: every
    sample's state, reference and torque as numpy arrays in ``Result.timeseries``.

    Raises ValueError for a bad key or value (the CLI's message), KeyError for an unknown scheme or
    signal; a diverging run is a result (status "diverged"), not an error.
    """
    pairs = _pairs(scheme, signal, gains, eta, params, keys,
                   None if compensator is None else _compensator_name(compensator))
    instance = None if compensator is None else _for_run(compensator)
    name = None if compensator is None else _python_scheme(_compensator_name(compensator), pairs)
    try:
        d = _registry_errors(_rct.run, pairs, _config(config), _flag("timeseries", timeseries),
                             instance)
    except (ConfigError, KeyError):  # refused before the loop started: the instance did not run
        raise
    except BaseException:
        if instance is not None:
            instance._rct_ran = True
        raise
    if instance is not None:
        instance._rct_ran = True
    return _result(d, name)


# run()'s own arguments, which a run_many entry takes by the same names.
_RUN_ARGUMENTS = ("scheme", "signal", "gains", "eta", "params", "timeseries", "compensator")


def _split_entry(entry: Mapping[str, Any]) -> Tuple[Dict[str, Any], Dict[str, Any]]:
    """A run_many or sweep entry: run()'s own arguments, and the parameter keys."""
    return ({k: v for k, v in entry.items() if k in _RUN_ARGUMENTS},
            {k: v for k, v in entry.items() if k not in _RUN_ARGUMENTS})


def _entry_pairs(own: Mapping[str, Any], keys: Dict[str, Any], eta: Any) -> List[Tuple[str, str]]:
    compensator = own.get("compensator")
    return _pairs(own.get("scheme"), own.get("signal"), own.get("gains"), eta, own.get("params"),
                  keys, None if compensator is None else _compensator_name(compensator),
                  _RUN_ARGUMENTS)


def _numbered(i: int, e: BaseException) -> BaseException:
    """The same exception, its message prefixed with the run's place in the input."""
    return type(e)("run %d: %s" % (i, e.args[0] if e.args else e))


def _jobs(jobs: Any) -> int:
    if isinstance(jobs, (bool, np.bool_)) or not isinstance(
            jobs, (int, float, np.integer, np.floating)):
        raise TypeError("jobs: expected a count, not %s" % type(jobs).__name__)
    if not (float(jobs).is_integer() and (jobs == -1 or jobs >= 1)):
        raise ValueError("jobs = %r: expected a count >= 1, or -1 for every core" % (jobs,))
    return os.cpu_count() or 1 if jobs == -1 else int(jobs)


def run_many(runs: Iterable[Mapping[str, Any]], jobs: int = 1, *, config=None) -> List[Result]:
    """Many runs, each a dict of ``run``'s own arguments and keys, by the same names
    (``{"scheme": "B", "gains": "low", "eta": 1e-3, "sim__cycles": 4}``, dotted keys too, and
    ``params``, ``timeseries``, ``compensator``). The C++ runs go on ``jobs`` threads with the GIL
    released (-1: every core); a run with a Python compensator or a time series runs on the
    calling thread. Results come in input order and do not depend on ``jobs``. Ctrl-C stops them
    all."""
    n = _jobs(jobs)
    entries: List[Tuple[List[Tuple[str, str]], Dict[str, Any]]] = []
    for i, r in enumerate(runs):
        try:
            if not isinstance(r, Mapping):
                raise TypeError("expected a dict of run()'s arguments and keys, not %s"
                                % type(r).__name__)
            own, keys = _split_entry(r)
            pairs = _entry_pairs(own, dict(keys), own.get("eta"))
            if own.get("compensator") is not None or _flag("timeseries",
                                                          own.get("timeseries", False)):
                # Run by run() below; its pairs were checked now, before the batch runs.
                entries.append(([], dict(own, **keys)))
            else:
                entries.append((pairs, {}))
        except (ValueError, KeyError, TypeError) as e:
            raise _numbered(i, e) from None
    at = [i for i, (_, single) in enumerate(entries) if not single]  # batch index -> input index
    batch = [entries[i][0] for i in at]
    try:
        done = iter(_registry_errors(_rct.run_many, batch, _config(config), n) if batch else [])
    except (ValueError, KeyError) as e:
        # The module numbers the batch's runs: name the run by its place in the input.
        text = str(e.args[0] if e.args else e)
        head, sep, rest = text.partition(": ")
        if sep and head.startswith("run ") and head[4:].isdigit() and int(head[4:]) < len(at):
            text = "run %d: %s" % (at[int(head[4:])], rest)
        raise type(e)(text) from None
    out: List[Result] = []
    for i, (_, single) in enumerate(entries):
        if not single:
            out.append(_result(next(done)))
            continue
        try:
            out.append(run(config=config, **single))
        except (ValueError, KeyError, TypeError) as e:
            raise _numbered(i, e) from None
    return out


@dataclass
class Tuned:
    """A tuned gain: its key (or attribute), its value (None when every value diverged), the
    objective there (NaN when nothing was found), the run at it, the tuner's trace (every
    distinct evaluation, in order; ``diverged_at_s`` None for a run that did not diverge) and the
    axis searched on."""

    key: str
    value: Optional[float]
    found: bool
    objective: float
    evaluations: int
    edge: float  # the smallest gain above the best that diverged (NaN: none)
    on_bound: bool
    result: Result
    trace: List[Dict[str, Any]] = field(default_factory=list)
    scale: str = "log"  # the axis the candidates were spaced on: "log" or "linear"


def _log10_bound(name: str, v: Any) -> float:
    """A tuner bound given in the gain's own units, as the log10 the tuner searches on."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise TypeError("%s: expected a number (the gain in its own units), not %s"
                        % (name, type(v).__name__))
    x = float(v)
    if not (math.isfinite(x) and x > 0):
        raise ValueError("%s = %r: expected a positive, finite gain in its own units (the tuner "
                         "searches its logarithm)" % (name, v))
    return math.log10(x)


def _bounds(lo: Any, hi: Any) -> Tuple[Optional[float], Optional[float]]:
    lo10 = None if lo is None else _log10_bound("lo", lo)
    hi10 = None if hi is None else _log10_bound("hi", hi)
    if lo10 is not None and hi10 is not None and not lo10 < hi10:
        raise ValueError("lo = %r must be below hi = %r" % (lo, hi))
    return lo10, hi10


def tune(scheme: Optional[str] = None, signal: Optional[str] = None,
         gains: Optional[str] = None, *, config=None, params: Optional[Mapping[str, Any]] = None,
         lo: Optional[float] = None, hi: Optional[float] = None,
         tuner: Optional[Mapping[str, Any]] = None,
         compensator: Any = None,
         attribute: Optional[str] = None, **keys) -> Tuned:
    """Tunes a learning gain by the harness's tuner (``rct tune``) between ``lo`` and ``hi``, given
    in the gain's own units (``lo=1e-5, hi=1e-2`` for eta): a global pass over the gain's
    logarithm (candidates log-spaced, as a gain spanning decades needs), then a local polish;
    ``tuner={"scale": "linear"}`` spaces them on the gain itself (a gain known within a decade).

    Without ``compensator``: the scheme's own gain (eta for the network schemes; lo, hi default to
    the scheme's own search interval). With ``compensator`` (a class or factory giving a fresh
    ``rct.Compensator``, or an instance, deep-copied for every candidate) and ``attribute``: that
    attribute of it, set before each run; lo and hi
    are then required. Bounds that are not positive and finite, or lo >= hi, are refused before
    any run. ``tuner``: global_evals, local_evals, global_algorithm, local_algorithm, objective
    ("Ep", "Ev", "Ec"), guard_cycles, guard_margin, guard_ev_factor.
    """
    pairs = _pairs(scheme, signal, gains, None, params, keys,
                   None if compensator is None else _compensator_name(compensator),
                   _TUNE_KEYWORDS)
    t = dict(tuner or {})
    lo10, hi10 = _bounds(lo, hi)
    if compensator is None:
        if attribute is not None:
            raise ValueError("attribute= tunes a Python compensator: pass compensator= too")
        d = _registry_errors(_rct.tune, pairs, _config(config), t, lo10, hi10)
        name = None
    else:
        if attribute is None or lo10 is None or hi10 is None:
            raise ValueError("tuning a Python compensator needs attribute=, lo= and hi= (the "
                             "attribute's own units)")
        name = _python_scheme(_compensator_name(compensator), pairs)
        d = _registry_errors(_rct.tune_python, pairs, _config(config), t, _factory(compensator),
                             attribute, lo10, hi10)
    trace = [dict(e, diverged_at_s=e["diverged_at_s"] if e["diverged"] else None)
             for e in d["trace"]]
    objective = d["objective"] if d["found"] else math.nan
    return Tuned(d["key"], d["value"], d["found"], objective, d["evaluations"], d["edge"],
                 d["on_bound"], _result(d["result"], name), trace, d["scale"])


def _row_joints(header: List[str], rows: List[List[str]]) -> List[Optional[int]]:
    """Each row's joint count, from its robot column (None where it cannot be read)."""
    if "robot" not in header:
        return [None] * len(rows)
    i = header.index("robot")
    counts: Dict[str, Optional[int]] = {}
    for r in rows:
        name = r[i] if i < len(r) else ""
        if name not in counts:
            try:
                counts[name] = _rct.robot_joints(name)
            except ValueError as e:
                warnings.warn("robot %r: %s; its per-joint cells count as given (one number as "
                              "three joints)" % (name, e))
                counts[name] = None
    return [counts[r[i] if i < len(r) else ""] for r in rows]


def _spread(cells: List[str], joints: List[Optional[int]],
            width: int) -> Tuple[List[List[str]], int]:
    """The cells of a three-valued (width 3) or per-joint (width 0) column as equally long lists,
    and their length.
    A per-joint column has as many entries as the most joints of its rows' robots (the robot
    column; a robot that cannot be read counts as its cell's length, or 3 for one number): one
    number fills its row's joints, and a row of fewer joints is empty (NaN) beyond them."""
    lists = [c.split(",") for c in cells]
    if width == 3:
        return [p * 3 if len(p) == 1 else p for p in lists], 3
    own = [len(p) if len(p) > 1 else (j if j is not None else 3) for p, j in zip(lists, joints)]
    n = max(own) if own else 3  # a file without rows: the built-in arm's three
    return [(p * m if len(p) == 1 else p) + [""] * (n - m) for p, m in zip(lists, own)], n


def _frame(path, triples: Mapping[str, int]):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError("%s: empty file" % path)
    return _frame_of(rows, triples)


def _frame_of(rows: List[List[str]], triples: Mapping[str, int]):
    import pandas as pd

    header = [_rct.current_column_name(h) for h in rows[0]]
    joints = _row_joints(header, rows[1:])
    columns: Dict[str, list] = {}
    for i, name in enumerate(header):
        cells = [r[i] if i < len(r) else "" for r in rows[1:]]
        width = triples.get(name, 1)
        if width in (0, 3):
            parts, n = _spread(cells, joints, width)
            for j in range(n):
                columns["%s_%d" % (name, j + 1)] = _typed_column([p[j] for p in parts])
        else:
            columns[name] = _typed_column(cells)
    return pd.DataFrame(columns)


def _typed_column(cells: List[str]) -> list:
    """Cells typed one by one; in a column of numbers an empty cell (a measure that does not
    apply, a row without a learning gain) is NaN, so the column stays numeric, and a column of
    empty cells is NaN throughout (as pandas.read_csv reads it)."""
    values = [_cell(c) for c in cells]
    filled = [v for v, c in zip(values, cells) if c != ""]
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in filled):
        if any(c == "" for c in cells):
            return [float("nan") if c == "" else float(v) for v, c in zip(values, cells)]
    return values


def _cell(text: str) -> Any:
    if text == "true":
        return True
    if text == "false":
        return False
    try:
        v = float(text)
    except ValueError:
        return text
    if math.isfinite(v) and v == int(v) and all(c not in text for c in ".eEni"):
        return int(v)
    return v


def read_sweep(path) -> "pandas.DataFrame":  # noqa: F821
    """A merged sweep or study CSV (``rct merge``) as a DataFrame: numbers as numbers, true/false
    as bools, every three-valued parameter (task.centre_m, ...) as three columns key_1, key_2,
    key_3, and every per-joint one (gains.kp, ...) as one column per joint of the rows' robots
    (key_1 ... key_N; NaN beyond a row's own joints)."""
    return _frame(path, _sweep_widths())


def _sweep_widths() -> Dict[str, int]:
    return {k: (0 if p.per_joint else p.width) for k, p in params().items()}


def _grid(runs: Any, common: Mapping[str, Any]) -> List[Dict[str, Any]]:
    if isinstance(runs, Mapping):
        if not runs:
            raise ValueError("grid: expected at least one axis (a key and its list of values)")
        axes = []
        for k, values in runs.items():
            if isinstance(values, (str, bytes)) or not isinstance(
                    values, (list, tuple, np.ndarray, range)) or np.ndim(values) < 1 or \
                    len(values) == 0:
                raise ValueError("grid axis %r: expected a non-empty list of values" % (k,))
            axes.append((k, list(values)))
        return [dict(common, **dict(zip([k for k, _ in axes], combo)))
                for combo in itertools.product(*[v for _, v in axes])]
    out = []
    for i, r in enumerate(runs):
        if not isinstance(r, Mapping):
            raise TypeError("run %d: expected a dict of run()'s arguments and keys, not %s"
                            % (i, type(r).__name__))
        out.append(dict(common, **r))
    return out


def sweep(runs: Any, jobs: int = -1, *, config=None, tuner: Optional[Mapping[str, Any]] = None,
          lo: Optional[float] = None, hi: Optional[float] = None,
          **common) -> "pandas.DataFrame":  # noqa: F821
    """A parameter sweep as one tidy DataFrame: the rows ``rct sweep`` and ``rct merge`` write for
    the same runs (the same run ids, columns and numbers), typed as ``read_sweep`` types them.

    ``runs``: a grid, a dict from ``run``'s arguments or keys to lists of values (every
    combination: ``{"scheme": ["A", "B"], "gains": ["high", "low"]}``), or a list of dicts as
    ``run_many`` takes; ``common`` keys apply to every run. ``eta="tuned"`` tunes the scheme's
    learning gain first (``tuner=``, and ``lo``, ``hi`` in eta's units, as in ``tune``; the
    harness's interval by default). Identical runs run once; rows are sorted by
    id. ``jobs``: C++ threads, the GIL released (-1: every core). Python compensators and time
    series are ``run``'s and ``run_many``'s.
    """
    n = _jobs(jobs)
    lo10, hi10 = _bounds(lo, hi)
    entries = _grid(runs, common)
    pairs, tuned = [], []
    for i, e in enumerate(entries):
        try:
            own, keys = _split_entry(e)
            if own.get("compensator") is not None or own.get("timeseries"):
                raise ValueError("sweep runs the C++ schemes: compensator= and timeseries= are "
                                 "run's and run_many's")
            eta = own.get("eta")
            for name in ("learning.eta", "learning__eta"):
                if isinstance(keys.get(name), str):
                    eta = keys.pop(name)
            is_tuned = isinstance(eta, str) and eta == "tuned"
            pairs.append(_entry_pairs(own, keys, None if is_tuned else eta))
            tuned.append(is_tuned)
        except (ValueError, KeyError, TypeError) as err:
            raise _numbered(i, err) from None
    text = _registry_errors(_rct.sweep_csv, pairs, tuned, _config(config), dict(tuner or {}),
                            lo10, hi10, n)
    return _frame_of(list(csv.reader(text.splitlines())), _sweep_widths())


def read_table(path) -> "pandas.DataFrame":  # noqa: F821
    """A reproduction's table (table1.csv, tuned_gains.csv, cycles.csv, ...) or metrics.csv as a
    DataFrame, typed as read_sweep types it."""
    return read_sweep(path)
