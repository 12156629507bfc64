"""The Gymnasium environments `qsls.gym`: Gymnasium's own checker, the vector env against
Gymnasium's SyncVectorEnv over the single env (a second implementation of batching and
next-step autoreset), reproducible seeds, and a zero residual that flies exactly `qsls.run`."""
import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode, SyncVectorEnv

import qsls
import qsls.gym
from qsls.gym import SlungLoadEnv, SlungLoadVectorEnv

SHORT = {"duration_s": 0.4, "window_s": [0.0, 0.4]}  # 40 steps of 10 ms: episodes end in a test


@pytest.mark.parametrize("mode", ["residual", "ctbr"])
@pytest.mark.parametrize("plant", ["analytic", "mujoco"])
def test_gymnasiums_check_env_passes(mode, plant):
    check_env(SlungLoadEnv(mode=mode, plant=plant, initial_spread=0.1), skip_render_check=True)


def test_the_registered_id_makes_both_environments():
    env = gym.make("qsls/SlungLoad-v0", mode="ctbr")
    check_env(env.unwrapped, skip_render_check=True)
    vec = gym.make_vec("qsls/SlungLoad-v0", num_envs=3, vectorization_mode="vector_entry_point")
    assert isinstance(vec.unwrapped, SlungLoadVectorEnv) and vec.num_envs == 3
    assert vec.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP


def run_vector(env, actions, seed):
    out = [env.reset(seed=seed)[0]]
    for a in actions:
        obs, reward, terminated, truncated, _ = env.step(a)
        out.append((obs.copy(), reward.copy(), terminated.copy(), truncated.copy()))
    return out


@pytest.mark.parametrize("mode", ["ctbr", "residual"])
def test_the_vector_env_steps_as_gymnasiums_sync_vector_env_of_the_single_env(mode):
    n = 4
    kwargs = dict(mode=mode, set=SHORT, initial_spread=0.05)
    rng = np.random.default_rng(3)
    actions = rng.uniform(-1, 1, size=(130, n, 4)) * 0.3  # three episodes each, autoresets between
    ours = run_vector(SlungLoadVectorEnv(n, **kwargs), actions, seed=11)
    sync = SyncVectorEnv([lambda: SlungLoadEnv(**kwargs) for _ in range(n)],
                         autoreset_mode=AutoresetMode.NEXT_STEP)
    theirs = run_vector(sync, actions, seed=11)
    np.testing.assert_array_equal(ours[0], theirs[0])
    ended = 0
    for a, b in zip(ours[1:], theirs[1:]):
        for x, y in zip(a, b):
            np.testing.assert_array_equal(x, y)
        ended += int(a[2].sum() + a[3].sum())
    assert ended >= 2 * n  # the autoreset was exercised


def test_the_same_seeds_give_the_same_episodes_and_other_seeds_others():
    kwargs = dict(mode="ctbr", set=SHORT, initial_spread=0.05, plant="rigid")
    actions = np.random.default_rng(5).uniform(-0.2, 0.2, size=(60, 3, 4))
    a = run_vector(SlungLoadVectorEnv(3, **kwargs), actions, seed=7)
    b = run_vector(SlungLoadVectorEnv(3, **kwargs), actions, seed=7)
    c = run_vector(SlungLoadVectorEnv(3, **kwargs), actions, seed=8)
    np.testing.assert_array_equal(a[0], b[0])
    assert not np.array_equal(a[0], c[0])
    for x, y in zip(a[1:], b[1:]):
        np.testing.assert_array_equal(x[0], y[0])
        np.testing.assert_array_equal(x[1], y[1])


@pytest.mark.parametrize("scenario,plant", [("sim-lissajous", "analytic"), ("exp-lissajous-0.5", "mujoco")])
def test_a_zero_residual_flies_exactly_the_law(scenario, plant):
    sets = {"control_period_s": 0.01, "duration_s": 3.0, "window_s": [1.0, 3.0]}
    run = qsls.run(scenario, plant=plant, set=sets)
    env = SlungLoadEnv(scenario, mode="residual", plant=plant, set=sets, control_period=None)
    obs, info = env.reset()
    errors, commands = [info["load_error_m"]], [env.law_command()]
    done = False
    while not done:
        obs, reward, terminated, truncated, info = env.step(np.zeros(4))
        errors.append(info["load_error_m"])
        commands.append(env.law_command())
        assert reward == -info["load_error_m"]
        done = terminated or truncated
    assert truncated and not terminated
    np.testing.assert_array_equal(errors, run.timeseries["load_error_m"])
    commands = np.array(commands)
    np.testing.assert_array_equal(commands[:, 0], run.timeseries["thrust_n"])
    for i, a in enumerate("xyz"):
        np.testing.assert_array_equal(commands[:, 1 + i], run.timeseries[f"body_rate_{a}_rad_s"])


@pytest.mark.parametrize("mode", ["ctbr", "residual"])
def test_an_action_is_the_documented_command(mode):
    """The env against a loop of Plant and Controller given the command the docs define."""
    # no disturbances and the true state seen: the env's loop is then the plain one below
    sets = {"control_period_s": 0.01, "disturbance.brownian": False,
            "sensing.motion_capture": False}
    s = qsls.scenario("hover", set=sets)
    m = s["controller"]["model"]
    hover = (m["m_q"] + m["m_l"]) * m["g"]
    env = SlungLoadEnv("hover", mode=mode, plant="rigid", set=sets, control_period=None,
                       thrust_scale=0.5, rate_scale=2.0, residual_thrust=0.1, residual_rate=0.5)
    env.reset()
    plant = qsls.Plant.from_scenario("hover", set=sets, plant="rigid")
    law = qsls.Controller.from_scenario("hover", set=sets, plant="rigid")
    actions = np.random.default_rng(2).uniform(-1, 1, size=(30, 4)) * 0.2
    for i, a in enumerate(actions):
        if mode == "ctbr":
            command = np.concatenate([[hover * (1 + 0.5 * a[0])], 2.0 * a[1:]])
        else:
            base = law.update(i * 0.01, plant.measurement)
            command = base + np.concatenate([[0.1 * hover * a[0]], 0.5 * a[1:]])
        for _ in range(10):
            plant.step(command)
        obs, *_ = env.step(a)
        truth = plant.measurement
        np.testing.assert_array_equal(obs[12:21], truth[12:21])  # attitude
        np.testing.assert_array_equal(obs[21:24], truth[9:12])  # quadrotor velocity


def test_bad_environment_input_raises():
    with pytest.raises(qsls.Error, match="action mode"):
        SlungLoadEnv(mode="torque")
    with pytest.raises(qsls.Error, match="num_envs"):
        SlungLoadVectorEnv(0)
    with pytest.raises(qsls.Error, match="preview_dt"):
        SlungLoadEnv(preview_dt=-1)
    env = SlungLoadEnv(set=SHORT)
    env.reset()
    with pytest.raises(qsls.Error, match="not finite"):
        env.step(np.array([np.nan, 0, 0, 0]))
    vec = SlungLoadVectorEnv(2)
    vec.reset()
    with pytest.raises(qsls.Error, match="2 x 4"):
        vec._f.step(np.zeros((3, 4)), True)
    for _ in range(40):
        env.step(np.zeros(4))
    with pytest.raises(qsls.Error, match="reset"):
        env.step(np.zeros(4))
