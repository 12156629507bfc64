"""qsls in Python: the scenarios, the control laws and the plants of qsls as Python objects.

Frame and units: the paper's inertial frame with ``e3`` pointing down, SI units.

- :func:`scenarios`, :func:`scenario`: the built-in scenarios, a scenario as a dict.
- :func:`run`: fly a scenario (as ``qsls run`` does) and get its summary and time series.
- :func:`sweep`: many runs of one scenario (as ``qsls sweep`` does).
- :class:`Controller`: any law of qsls; ``update(t, measurement) -> command``.
- :class:`Plant`: any plant (``analytic``, ``rigid``, ``mujoco``); ``step(command)``.
- :mod:`qsls.gym`: Gymnasium environments (``qsls/SlungLoad-v0``).
- :mod:`qsls.animate`: a run's video through MuJoCo's offscreen renderer (``qsls animate``).

A *measurement* is a float array of 21: the load's position and velocity, the quadrotor's
position and velocity (3 each) and its attitude ``R`` (body to inertial) row by row. A
*command* is 4: the collective thrust ``T`` [N] and the body rates ``omega_Q`` [rad/s, body
frame]. Bad input raises :class:`Error` (a ``ValueError``) with the message the CLI prints.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

try:  # the MuJoCo plant links libmujoco.so.3.17.0: the mujoco wheel's copy, loaded first
    import mujoco as _mujoco  # noqa: F401
except ImportError:  # the analytic and rigid plants work without it
    _mujoco = None

from . import _qsls
from ._qsls import Error

__all__ = [
    "Error", "Run", "Controller", "Plant", "scenarios", "scenario", "run", "sweep", "laws",
    "plants", "MEASUREMENT_FIELDS", "COMMAND_FIELDS",
]

#: The 21 entries of a measurement, in order.
MEASUREMENT_FIELDS: Tuple[str, ...] = tuple(
    [f"p_load_{a}" for a in "xyz"] + [f"v_load_{a}" for a in "xyz"]
    + [f"p_quad_{a}" for a in "xyz"] + [f"v_quad_{a}" for a in "xyz"]
    + [f"R_{r}{c}" for r in range(3) for c in range(3)]
)
#: The 4 entries of a command, in order.
COMMAND_FIELDS: Tuple[str, ...] = ("thrust", "body_rate_x", "body_rate_y", "body_rate_z")

ScenarioLike = Union[str, Mapping[str, Any]]


def scenarios() -> List[str]:
    """The names of the built-in scenarios (``qsls list``)."""
    return list(_qsls.scenarios())


def laws() -> List[str]:
    """Every control law by name (``--controller``)."""
    return list(_qsls.laws())


def plants() -> List[str]:
    """Every plant by name (``--plant``)."""
    return list(_qsls.plants())


def scenario(name: ScenarioLike, set: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]:
    """A scenario (a built-in name, a JSON file's path or a dict) with every default written
    out and ``set`` applied (``{"controller.gains.k_l": 5}`` as ``--set controller.gains.k_l=5``)."""
    return json.loads(_qsls.scenario_json(_plain(name), _plain_set(set)))


@dataclass(frozen=True)
class Run:
    """A flown scenario: ``summary`` (what ``summary.json`` holds) and ``timeseries`` (column
    name -> array, the columns of ``timeseries.csv``, one row per logged control step)."""

    summary: Dict[str, Any]
    timeseries: Dict[str, np.ndarray]

    def to_pandas(self):  # pragma: no cover - pandas is optional
        """The time series as a ``pandas.DataFrame`` (pandas must be installed)."""
        import pandas as pd

        return pd.DataFrame(self.timeseries)


def run(scenario: ScenarioLike, plant: Optional[str] = None, controller: Optional[str] = None,
        set: Optional[Mapping[str, Any]] = None, log_every: int = 1) -> Run:
    """Fly ``scenario`` as ``qsls run`` does: the same summary, and the time series to the last
    bit. ``plant`` and ``controller`` override the scenario's (``--plant``, ``--controller``);
    every ``log_every``-th control step is kept (the summary is over all of them). The GIL is
    released while it flies."""
    summary, names, table = _qsls.run(_plain(scenario), plant, controller, _plain_set(set), log_every)
    table = np.asarray(table)
    return Run(json.loads(summary), {n: np.ascontiguousarray(table[:, i]) for i, n in enumerate(names)})


def sweep(scenario: str, runs: int, vary: Optional[Mapping[str, Tuple[float, float]]] = None,
          set: Optional[Mapping[str, Any]] = None, plant: Optional[str] = None,
          controller: Optional[str] = None, seed: int = 1) -> Dict[str, Any]:
    """``qsls sweep``: ``runs`` flights of a built-in scenario (or a file) with random seeds and
    ``vary`` = ``{key: (lo, hi)}`` drawn uniformly; what ``sweep.json`` holds (statistics and
    every run). Runs in parallel with the GIL released."""
    return json.loads(_qsls.sweep(scenario, runs, dict(vary or {}), _plain_set(set), plant,
                                  controller, seed))


class Controller:
    """A control law with its reference trajectory.

    ``spec`` is a scenario's ``controller`` section (``{"kind": "geometric"}``, gains,
    options; ``None``: the default UDE law), ``trajectory`` a scenario's ``trajectory``
    section (``None``: hover at ``[0, 0, -1]``)."""

    def __init__(self, spec: Optional[Mapping[str, Any]] = None,
                 trajectory: Optional[Mapping[str, Any]] = None, *, _native=None):
        self._c = _native if _native is not None else _qsls.Controller(
            None if spec is None else json.dumps(spec),
            None if trajectory is None else json.dumps(trajectory))

    @classmethod
    def from_scenario(cls, scenario: ScenarioLike, set: Optional[Mapping[str, Any]] = None,
                      plant: Optional[str] = None, controller: Optional[str] = None) -> "Controller":
        """The law and trajectory ``qsls run`` flies for this scenario."""
        return cls(_native=_qsls.Controller.from_scenario(_plain(scenario), _plain_set(set), plant,
                                                         controller))

    def update(self, t: float, measurement: np.ndarray, reference: Optional[np.ndarray] = None) -> np.ndarray:
        """The command (4) at time ``t`` [s] for a measurement (21); the reference is the
        trajectory's at ``t`` unless ``reference`` (6 x 3: ``p_d`` and its derivatives 1-5) is given."""
        m = np.ascontiguousarray(measurement, dtype=np.float64)
        r = None if reference is None else np.ascontiguousarray(reference, dtype=np.float64)
        return self._c.update(float(t), m, r)

    @property
    def diagnostics(self) -> Optional[Dict[str, Any]]:
        """The last update's errors, cable state and the law's own terms (``None`` before one)."""
        return self._c.diagnostics

    @property
    def name(self) -> str:
        return self._c.name

    @property
    def spec(self) -> Dict[str, Any]:
        """The law's whole spec, every default written out."""
        return json.loads(self._c.spec_json)

    def reset(self) -> None:
        """Back to just built."""
        self._c.reset()

    def save_state(self) -> bytes:
        """Everything the law carries between updates, as versioned bytes."""
        return self._c.save_state()

    def restore_state(self, state: bytes) -> None:
        """Continue from :meth:`save_state`'s bytes; another law's or a damaged state raises
        :class:`Error` and changes nothing."""
        self._c.restore_state(bytes(state))


class Plant:
    """A simulated quadrotor with its slung load: ``kind`` is ``analytic`` (the paper's model),
    ``rigid`` or ``mujoco``; ``params`` a scenario's ``plant`` section (true masses, airframe,
    rate loop), ``initial`` its ``initial`` section; ``dt`` the physics step [s]."""

    def __init__(self, kind: str = "analytic", params: Optional[Mapping[str, Any]] = None,
                 initial: Optional[Mapping[str, Any]] = None, dt: float = 1e-3, *, _native=None):
        self._p = _native if _native is not None else _qsls.Plant(
            kind, None if params is None else json.dumps(params),
            None if initial is None else json.dumps(initial), float(dt))

    @classmethod
    def from_scenario(cls, scenario: ScenarioLike, set: Optional[Mapping[str, Any]] = None,
                      plant: Optional[str] = None) -> "Plant":
        """The plant ``qsls run`` flies for this scenario, at its initial state."""
        return cls(_native=_qsls.Plant.from_scenario(_plain(scenario), _plain_set(set), plant))

    def step(self, command: np.ndarray, load_force: Optional[np.ndarray] = None,
             quad_force: Optional[np.ndarray] = None) -> float:
        """One physics step holding ``command`` (4) and the external forces [N]; the cable
        tension over the step [N]."""
        f = lambda v: None if v is None else np.ascontiguousarray(v, dtype=np.float64)  # noqa: E731
        return self._p.step(np.ascontiguousarray(command, dtype=np.float64), f(load_force), f(quad_force))

    @property
    def measurement(self) -> np.ndarray:
        """The true state as a measurement (21)."""
        return self._p.measurement

    @property
    def state(self) -> Dict[str, np.ndarray]:
        """The true state by name: positions, velocities, the attitude matrix, the time."""
        m = self._p.measurement
        return {"load_position": m[0:3], "load_velocity": m[3:6], "quad_position": m[6:9],
                "quad_velocity": m[9:12], "attitude": m[12:21].reshape(3, 3), "time": self._p.time}

    @property
    def time(self) -> float:
        return self._p.time

    @property
    def timestep(self) -> float:
        return self._p.timestep

    @property
    def kind(self) -> str:
        return self._p.kind

    def save_state(self) -> bytes:
        return self._p.save_state()

    def restore_state(self, state: bytes) -> None:
        """Continue from :meth:`save_state`'s bytes; another plant's or a damaged state raises
        :class:`Error` and changes nothing."""
        self._p.restore_state(bytes(state))


def _plain(s: ScenarioLike):
    return s if isinstance(s, str) else dict(s)


def _plain_set(set: Optional[Mapping[str, Any]]):
    return None if set is None else dict(set)
