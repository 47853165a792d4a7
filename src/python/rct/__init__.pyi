# Type hints of the rct package (src/python/rct/__init__.py documents each name).
from dataclasses import dataclass
from os import PathLike
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt
import matplotlib.figure
import pandas

_Path = Union[str, PathLike[str]]

class ConfigError(ValueError): ...

class Sample:
    k: int
    t: float
    T: float
    period: float
    k_cycle: int
    q_des: np.ndarray
    qdot_des: np.ndarray
    qddot_des: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    e: np.ndarray
    edot: np.ndarray
    eddot: np.ndarray
    kp: np.ndarray
    kd: np.ndarray
    D_hat: np.ndarray
    h_hat: np.ndarray
    f_hat: np.ndarray
    tau_applied: np.ndarray
    reset: bool

@dataclass(frozen=True)
class Parameter:
    key: str
    default: Any
    description: str
    choices: Tuple[str, ...]
    width: int
    per_joint: bool = ...

@dataclass(frozen=True)
class Model:
    D: np.ndarray
    Cqd: np.ndarray
    G: np.ndarray
    friction: np.ndarray
    x: np.ndarray

class Compensation:
    phi_a: Optional[np.ndarray]
    phi_d: Optional[np.ndarray]
    phi_q: Optional[np.ndarray]
    phi_tau: Optional[np.ndarray]
    def __init__(self, phi_a: Optional[npt.ArrayLike] = ..., phi_d: Optional[npt.ArrayLike] = ...,
                 phi_q: Optional[npt.ArrayLike] = ...,
                 phi_tau: Optional[npt.ArrayLike] = ...) -> None: ...

class Compensator:
    def reset(self) -> None: ...
    def learn(self, sample: Sample) -> None: ...
    def compensate(self, sample: Sample) -> Optional[Compensation]: ...

@dataclass
class Result:
    Ep: float
    Ev: float
    Ec: float
    status: str
    diverged_at_s: Optional[float]
    message: str
    measures: Dict[str, Any]
    parameters: Dict[str, Any]
    cycle_Ep: np.ndarray
    cycle_Ev: np.ndarray
    timeseries: Optional[Dict[str, np.ndarray]] = ...
    @property
    def diverged(self) -> bool: ...
    def to_pandas(self) -> pandas.DataFrame: ...
    def plot(self, fig: Optional[matplotlib.figure.Figure] = ...) -> matplotlib.figure.Figure: ...

@dataclass
class Tuned:
    key: str
    value: Optional[float]
    found: bool
    objective: float
    evaluations: int
    edge: float
    on_bound: bool
    result: Result
    trace: List[Dict[str, Any]] = ...
    scale: str = ...

__version__: str
def version() -> str: ...
def params() -> Dict[str, Parameter]: ...
def schemes() -> Dict[str, str]: ...
def signals() -> Dict[str, str]: ...
def integrators() -> Dict[str, str]: ...

@dataclass(frozen=True)
class FileKey:
    takes: str
    meaning: str
    required: bool

@dataclass(frozen=True)
class FileTable:
    table: str
    about: str
    keys: Dict[str, FileKey]

def file_formats() -> Dict[str, List[FileTable]]: ...
def model(q: npt.ArrayLike, qd: Optional[npt.ArrayLike] = ..., *, motor_inertia: bool = ...,
          friction: bool = ..., robot: _Path = ...) -> Model: ...
def run(scheme: Optional[str] = ..., signal: Optional[str] = ..., gains: Optional[str] = ...,
        eta: Optional[float] = ..., *, config: Optional[_Path] = ..., timeseries: bool = ...,
        params: Optional[Mapping[str, Any]] = ..., compensator: Union[Compensator, Callable[[], Compensator], None] = ...,
        **keys: Any) -> Result: ...
def run_many(runs: Iterable[Mapping[str, Any]], jobs: int = ...,
             *, config: Optional[_Path] = ...) -> List[Result]: ...
def tune(scheme: Optional[str] = ..., signal: Optional[str] = ..., gains: Optional[str] = ..., *,
         config: Optional[_Path] = ..., params: Optional[Mapping[str, Any]] = ...,
         lo: Optional[float] = ..., hi: Optional[float] = ...,
         tuner: Optional[Mapping[str, Any]] = ...,
         compensator: Union[Compensator, Callable[[], Compensator], None] = ...,
         attribute: Optional[str] = ...,
         **keys: Any) -> Tuned: ...
def sweep(runs: Union[Mapping[str, Sequence[Any]], Iterable[Mapping[str, Any]]], jobs: int = ...,
          *, config: Optional[_Path] = ..., tuner: Optional[Mapping[str, Any]] = ...,
          lo: Optional[float] = ..., hi: Optional[float] = ..., **common: Any) -> pandas.DataFrame: ...
def read_sweep(path: _Path) -> pandas.DataFrame: ...
def read_table(path: _Path) -> pandas.DataFrame: ...
