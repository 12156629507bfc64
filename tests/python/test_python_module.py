"""The `qsls` Python module (python/, PyO3) against the CLI it wraps: the same summaries and time
series to the last bit, the same load path from a loop written in Python, states that continue
bit-identically, errors as exceptions with the CLI's message, the GIL released during sweeps."""
import json
import subprocess
import threading
import time

import numpy as np
import pytest

import qsls
from conftest import QSLS


def cli_run(tmp_path, scenario, *args):
    """`qsls run` into tmp_path: its summary and its time series (column -> array)."""
    subprocess.run([str(QSLS), "run", scenario, "--out", str(tmp_path), *args], check=True,
                   capture_output=True)
    summary = json.loads((tmp_path / "summary.json").read_text())
    header = (tmp_path / "timeseries.csv").read_text().split("\n", 1)[0].split(",")
    table = np.loadtxt(tmp_path / "timeseries.csv", delimiter=",", skiprows=1, ndmin=2)
    return summary, {name: table[:, i] for i, name in enumerate(header)}


def without_wall_time(summary):
    return {k: v for k, v in summary.items() if k != "wall_time_s"}


@pytest.mark.parametrize("scenario,plant,sets", [
    ("sim-lissajous", None, {}),
    ("exp-lissajous-1.0", "rigid", {"duration_s": 5.0, "window_s": [1.0, 5.0]}),
    ("exp-wind", "mujoco", {"duration_s": 3.0, "window_s": [1.0, 3.0]}),
])
def test_run_gives_the_clis_summary_and_time_series_to_the_bit(tmp_path, scenario, plant, sets):
    args = [a for k, v in sets.items() for a in ("--set", f"{k}={json.dumps(v)}")]
    if plant:
        args += ["--plant", plant]
    summary, series = cli_run(tmp_path, scenario, *args)
    run = qsls.run(scenario, plant=plant, set=sets)
    assert without_wall_time(run.summary) == without_wall_time(summary)
    assert list(run.timeseries) == list(series)
    for name, column in series.items():
        np.testing.assert_array_equal(run.timeseries[name], column, err_msg=name)


def test_log_every_keeps_every_nth_row():
    full = qsls.run("hover", set={"duration_s": 1.0, "window_s": [0.0, 1.0]})
    thin = qsls.run("hover", set={"duration_s": 1.0, "window_s": [0.0, 1.0]}, log_every=7)
    assert thin.summary == {**full.summary, "wall_time_s": thin.summary["wall_time_s"]}
    np.testing.assert_array_equal(thin.timeseries["p_load_x_m"], full.timeseries["p_load_x_m"][::7])


def fly_in_python(scenario, forces=None):
    """The loop `qsls run` flies, written with `Plant.step` and `Controller.update`; the load
    path (steps x 3). `forces(i)` gives the external forces (load, quadrotor) of control step i."""
    s = qsls.scenario(scenario)
    plant = qsls.Plant.from_scenario(scenario)
    law = qsls.Controller.from_scenario(scenario)
    period, dt = s["control_period_s"], s["plant_dt_s"]
    substeps = max(1, round(period / dt))
    steps = round(s["duration_s"] / period)
    path = np.empty((steps + 1, 3))
    for i in range(steps + 1):
        t = i * period
        m = plant.measurement
        path[i] = m[0:3]
        command = law.update(t, m)
        if i < steps:
            load, quad = forces(i) if forces else (None, None)
            for _ in range(substeps):
                plant.step(command, load, quad)
    return path


def test_a_python_loop_of_plant_and_controller_flies_the_clis_load_path_to_the_bit(tmp_path):
    _, series = cli_run(tmp_path, "sim-lissajous-nodist")
    path = fly_in_python("sim-lissajous-nodist")
    cli = np.stack([series[f"p_load_{a}_m"] for a in "xyz"], axis=1)
    np.testing.assert_array_equal(path, cli)


def test_the_same_loop_with_the_clis_disturbance_forces_flies_its_disturbed_path(tmp_path):
    # sim-lissajous: control and plant step both 1 ms, so the logged mean force of a control
    # step is the one force the plant was given
    _, series = cli_run(tmp_path, "sim-lissajous", "--set", "duration_s=5", "--set", "window_s=[1,5]")
    d_load = np.stack([series[f"d_load_{a}_n"] for a in "xyz"], axis=1)
    d_quad = np.stack([series[f"d_quad_{a}_n"] for a in "xyz"], axis=1)
    assert np.abs(d_load).max() > 0  # the run is disturbed

    def forces(i):
        return d_load[i], d_quad[i]

    scenario = qsls.scenario("sim-lissajous", set={"duration_s": 5, "window_s": [1, 5]})
    path = fly_in_python(scenario, forces)
    cli = np.stack([series[f"p_load_{a}_m"] for a in "xyz"], axis=1)
    np.testing.assert_array_equal(path, cli)


@pytest.mark.parametrize("plant_kind", ["analytic", "rigid", "mujoco"])
def test_saved_states_continue_bit_identically(plant_kind):
    plant = qsls.Plant.from_scenario("exp-lissajous-0.5", plant=plant_kind)
    law = qsls.Controller.from_scenario("exp-lissajous-0.5", plant=plant_kind)

    def fly(steps, t0):
        out = []
        for i in range(steps):
            t = t0 + i * 0.01
            command = law.update(t, plant.measurement)
            for _ in range(10):
                plant.step(command)
            out.append(np.concatenate([plant.measurement, command]))
        return np.array(out)

    fly(100, 0.0)
    saved = plant.save_state(), law.save_state()
    first = fly(100, 1.0)
    plant.restore_state(saved[0])
    law.restore_state(saved[1])
    np.testing.assert_array_equal(fly(100, 1.0), first)


def test_a_foreign_or_damaged_state_is_refused_and_changes_nothing():
    plant = qsls.Plant("analytic")
    law = qsls.Controller()
    before = plant.measurement
    with pytest.raises(qsls.Error):
        plant.restore_state(law.save_state())
    with pytest.raises(qsls.Error):
        law.restore_state(plant.save_state()[:-3])
    with pytest.raises(qsls.Error):
        qsls.Plant("rigid").restore_state(plant.save_state())
    np.testing.assert_array_equal(plant.measurement, before)


def cli_error(*args):
    r = subprocess.run([str(QSLS), *args], capture_output=True, text=True)
    assert r.returncode == 2, r
    return r.stderr


@pytest.mark.parametrize("call,cli_args", [
    (lambda: qsls.run("no-such-scenario"), ["run", "no-such-scenario"]),
    (lambda: qsls.run("hover", set={"plant_dt_s": 1e-300}), ["run", "hover", "--set", "plant_dt_s=1e-300"]),
    (lambda: qsls.run("hover", set={"no_such_key": 1}), ["run", "hover", "--set", "no_such_key=1"]),
    (lambda: qsls.run("hover", set={"plant.kind": "balloon"}), ["run", "hover", "--set", 'plant.kind="balloon"']),
    (lambda: qsls.run("hover", set={"controller.kind": "pid"}), ["run", "hover", "--set", 'controller.kind="pid"']),
    (lambda: qsls.run("hover", set={"initial.load_position": [1e308, 0, 0]}),
     ["run", "hover", "--set", "initial.load_position=[1e308,0,0]"]),
])
def test_bad_input_raises_the_message_the_cli_prints(call, cli_args):
    with pytest.raises(qsls.Error) as e:
        call()
    assert isinstance(e.value, ValueError)
    assert str(e.value) and str(e.value) in cli_error(*cli_args)


def test_an_unknown_plant_or_law_argument_names_the_known_ones():
    # the CLI's clap parser words these itself; the lists are the same
    with pytest.raises(qsls.Error, match="'balloon'.*analytic, mujoco, rigid"):
        qsls.run("hover", plant="balloon")
    with pytest.raises(qsls.Error, match="'pid'.*ude"):
        qsls.run("hover", controller="pid")


def test_bad_arrays_raise_and_nothing_ends_the_interpreter():
    plant = qsls.Plant("analytic")
    law = qsls.Controller()
    with pytest.raises(qsls.Error, match="21 numbers"):
        law.update(0.0, np.zeros(20))
    with pytest.raises(qsls.Error, match="not finite"):
        plant.step(np.array([np.nan, 0, 0, 0]))
    with pytest.raises(qsls.Error, match="load_force"):
        plant.step(np.array([2.5, 0, 0, 0]), load_force=np.array([np.inf, 0, 0]))
    with pytest.raises(qsls.Error, match="6 x 3"):
        law.update(0.0, plant.measurement, reference=np.zeros((5, 3)))
    nan_state = plant.measurement
    nan_state[0] = np.nan
    with pytest.raises(qsls.Error, match="load_position"):
        law.update(0.0, nan_state)
    with pytest.raises(qsls.Error):
        qsls.Plant("analytic", dt=1e-300)
    with pytest.raises(qsls.Error):
        qsls.Controller({"kind": "ude", "gains": {"k_l": -1}})
    # still alive, and the law still answers
    assert law.update(0.0, plant.measurement).shape == (4,)


def test_a_thread_keeps_running_while_a_sweep_runs():
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    thread = threading.Thread(target=tick)
    thread.start()
    time.sleep(0.05)
    start = time.perf_counter()
    result = qsls.sweep("hover", runs=6, set={"duration_s": 10.0, "window_s": [5.0, 10.0]})
    end = time.perf_counter()
    stop.set()
    thread.join()
    during = [t for t in ticks if start < t < end]
    assert len(result["runs"]) == 6
    # with the GIL held the thread would not tick at all during the sweep
    assert end - start > 0.05 and len(during) >= 10, (end - start, len(during))


def test_every_law_and_every_plant_is_reachable():
    assert set(qsls.laws()) >= {"ude", "ude-disturbance-free", "geometric"}
    assert set(qsls.plants()) == {"analytic", "rigid", "mujoco"}
    plant = qsls.Plant.from_scenario("hover")
    for law in qsls.laws():
        c = qsls.Controller.from_scenario("hover", controller=law)
        assert c.name == law or law.startswith(c.name)
        command = c.update(0.0, plant.measurement)
        assert np.isfinite(command).all()
        assert c.diagnostics is not None
    assert sorted(qsls.scenarios()) == sorted(
        line.split()[0] for line in subprocess.run([str(QSLS), "list"], check=True,
                                                     capture_output=True, text=True).stdout.splitlines()
        if line.strip() and not line.startswith(" "))
