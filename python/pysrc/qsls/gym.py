"""Gymnasium environments of qsls: a quadrotor carrying a cable-slung load (the cable can go
slack) that must make the load track a scenario's trajectory.

``qsls/SlungLoad-v0`` (registered on ``import qsls.gym``; ``gymnasium.make("qsls/SlungLoad-v0")``,
``gymnasium.make_vec("qsls/SlungLoad-v0", num_envs=256)``):

- :class:`SlungLoadEnv`: one environment.
- :class:`SlungLoadVectorEnv`: ``num_envs`` of them, stepped in Rust, in parallel, with the GIL
  released; batch numpy in and out; next-step autoreset (``metadata["autoreset_mode"]``).

Both fly the loop ``qsls run`` flies (the plant, its disturbances and the motion-capture loop
come from the scenario); each step is one control period (``control_period``, default the
scenario's own).

**Observation** (float64, ``24 + 3 * preview``; the sensor's view, paper frame with ``e3`` down,
SI units): ``[0:3]`` load position error ``p_L - p_d``; ``[3:6]`` load velocity error; ``[6:9]``
cable direction ``n`` (quadrotor minus load, normalised); ``[9:12]`` cable rate ``omega``;
``[12:21]`` attitude ``R`` row by row; ``[21:24]`` quadrotor velocity; then ``preview`` points
``p_d(t + j * preview_dt) - p_L``, ``j = 1..preview``.

**Action** (4 numbers in ``[-1, 1]``, clipped), by ``mode``:

- ``"ctbr"``: collective thrust and body rates, ``T = T_hover (1 + thrust_scale a0)``,
  ``omega_Q = rate_scale a[1:4]`` [rad/s]; ``T_hover = (m_Q + m_L) g`` of the controller's model.
- ``"residual"`` (default): added to the scenario's law (the UDE law unless ``controller`` says
  otherwise), ``T = T_law + residual_thrust T_hover a0``, ``omega_Q = omega_law +
  residual_rate a[1:4]``; a zero action flies the law exactly, so the law is the baseline a
  policy must beat.

**Reward**: ``-||p_L - p_d||`` (true state, metres) ``- action_penalty ||a||^2``.
**Terminated**: the load error passes the scenario's ``divergence_bound_m``, or the state stops
being finite. **Truncated**: at the scenario's ``duration_s``.

**Seeds**: ``reset(seed=s)`` seeds the environment's episode sequence; each episode draws its
disturbance and sensor noise seeds (and its initial offset, with ``initial_spread > 0``) from
it, so the same seed gives the same episodes. The first episode of a fresh environment without
a seed flies the scenario's own seeds (``qsls run``'s flight).
"""

from __future__ import annotations

from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _qsls

__all__ = ["SlungLoadEnv", "SlungLoadVectorEnv", "ENV_ID"]

ENV_ID = "qsls/SlungLoad-v0"


def _flights(num_envs: int, scenario, mode, plant, controller, set, control_period, preview,
             preview_dt, thrust_scale, rate_scale, residual_thrust, residual_rate,
             action_penalty, initial_spread):
    sets: Dict[str, Any] = dict(set or {})
    if control_period is not None:
        sets["control_period_s"] = float(control_period)
    return _qsls.Flights(
        scenario if isinstance(scenario, str) else dict(scenario), int(num_envs), mode, plant,
        controller, sets, int(preview), float(preview_dt), float(thrust_scale),
        float(rate_scale), float(residual_thrust), float(residual_rate), float(action_penalty),
        float(initial_spread))


class SlungLoadEnv(gymnasium.Env):
    """One slung-load environment (the module's docstring gives the observation, action,
    reward and seeds).

    :param scenario: a built-in scenario's name, a JSON file's path, or a dict.
    :param mode: ``"residual"`` or ``"ctbr"``.
    :param plant: ``"analytic"``, ``"rigid"`` or ``"mujoco"`` (default: the scenario's).
    :param controller: the law the residual is added to (default: the scenario's).
    :param set: ``{key: value}`` as ``qsls run --set key=value``.
    :param control_period: one step [s] (default: the scenario's ``control_period_s``).
    :param preview: reference points ahead in the observation; ``preview_dt`` their spacing [s].
    :param thrust_scale: ``ctbr`` thrust range, a fraction of hover thrust (default 1).
    :param rate_scale: ``ctbr`` body-rate range [rad/s] (default 5).
    :param residual_thrust: ``residual`` thrust range, a fraction of hover thrust (default 0.2).
    :param residual_rate: ``residual`` body-rate range [rad/s] (default 1).
    :param action_penalty: weight of ``||a||^2`` in the reward (default 0.01).
    :param initial_spread: each reset moves the whole system by up to this much per axis [m]
        (default 0: the scenario's initial state).
    """

    metadata = {"render_modes": []}

    def __init__(self, scenario: Union[str, Mapping[str, Any]] = "sim-lissajous",
                 mode: str = "residual", plant: Optional[str] = None,
                 controller: Optional[str] = None, set: Optional[Mapping[str, Any]] = None,
                 control_period: Optional[float] = 0.01, preview: int = 3,
                 preview_dt: float = 0.1, thrust_scale: float = 1.0, rate_scale: float = 5.0,
                 residual_thrust: float = 0.2, residual_rate: float = 1.0,
                 action_penalty: float = 0.01, initial_spread: float = 0.0):
        self._f = _flights(1, scenario, mode, plant, controller, set, control_period, preview,
                           preview_dt, thrust_scale, rate_scale, residual_thrust,
                           residual_rate, action_penalty, initial_spread)
        self.mode = mode
        n = self._f.obs_len
        self.observation_space = spaces.Box(-np.inf, np.inf, (n,), np.float64)
        self.action_space = spaces.Box(-1.0, 1.0, (4,), np.float64)
        self.control_period, self.duration = self._f.timing

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        obs = self._f.reset([seed])[0]
        return obs, self._info()

    def step(self, action):
        a = np.asarray(action, dtype=np.float64).reshape(1, 4)
        obs, reward, terminated, truncated = self._f.step(a, False)
        return obs[0], float(reward[0]), bool(terminated[0]), bool(truncated[0]), self._info()

    def law_command(self) -> np.ndarray:
        """The law's command ``[T, omega_Q]`` at the last observation (``residual`` mode)."""
        return self._f.law_commands()[0]

    def _info(self) -> Dict[str, float]:
        t, e = self._f.status()[0]
        return {"time_s": t, "load_error_m": e}


class SlungLoadVectorEnv(VectorEnv):
    """``num_envs`` slung-load environments stepped together in Rust (in parallel, GIL
    released); the parameters are :class:`SlungLoadEnv`'s. ``reset(seed=s)`` seeds environment
    ``i`` with ``s + i`` (or ``seed[i]`` for a list); an environment that ends is reset at the
    next ``step`` (its observation is the new episode's first, reward 0, neither flag set):
    Gymnasium's next-step autoreset."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs: int = 8, scenario: Union[str, Mapping[str, Any]] = "sim-lissajous",
                 mode: str = "residual", plant: Optional[str] = None,
                 controller: Optional[str] = None, set: Optional[Mapping[str, Any]] = None,
                 control_period: Optional[float] = 0.01, preview: int = 3,
                 preview_dt: float = 0.1, thrust_scale: float = 1.0, rate_scale: float = 5.0,
                 residual_thrust: float = 0.2, residual_rate: float = 1.0,
                 action_penalty: float = 0.01, initial_spread: float = 0.0):
        self._f = _flights(num_envs, scenario, mode, plant, controller, set, control_period,
                           preview, preview_dt, thrust_scale, rate_scale, residual_thrust,
                           residual_rate, action_penalty, initial_spread)
        self.num_envs = int(num_envs)
        self.mode = mode
        n = self._f.obs_len
        self.single_observation_space = spaces.Box(-np.inf, np.inf, (n,), np.float64)
        self.single_action_space = spaces.Box(-1.0, 1.0, (4,), np.float64)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.control_period, self.duration = self._f.timing

    def reset(self, *, seed: Union[int, Sequence[Optional[int]], None] = None,
              options: Optional[dict] = None):
        if seed is None:
            seeds: List[Optional[int]] = [None] * self.num_envs
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = [None if s is None else int(s) for s in seed]
        super().reset(seed=seeds[0] if seeds and seeds[0] is not None else None)
        return self._f.reset(seeds), {}

    def step(self, actions):
        a = np.ascontiguousarray(actions, dtype=np.float64).reshape(self.num_envs, 4)
        obs, reward, terminated, truncated = self._f.step(a, True)
        return obs, reward, terminated, truncated, {}

    def law_commands(self) -> np.ndarray:
        """The law's command ``[T, omega_Q]`` of each environment at its last observation."""
        return self._f.law_commands()


def register_envs() -> None:
    """Register ``qsls/SlungLoad-v0`` with Gymnasium (done on import)."""
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point="qsls.gym:SlungLoadEnv",
                           vector_entry_point="qsls.gym:SlungLoadVectorEnv")


register_envs()
