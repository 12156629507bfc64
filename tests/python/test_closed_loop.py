"""The plant FMU and the closed-loop SSP through real importers: fmpy (validate, FMU2Slave,
simulate_ssp) and libcosim (libcosimpy, the Open Simulation Platform's engine)."""
import ctypes
import json
import os
import pathlib
import shutil
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.logging import addLoggerProxy
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssv
from fmpy.validation import validate_fmu

from conftest import QSLS, ROOT
from test_fmu import FMI2_CS

PLANT = ROOT / "target" / "fmu" / "QslsPlant.fmu"
SSP = ROOT / "target" / "fmu" / "qsls-closed-loop.ssp"
WINDOW = (20.0, 60.0)  # sim-lissajous's steady-state window [s]


@pytest.fixture(scope="module")
def qsls_lissajous(tmp_path_factory):
    """`qsls run sim-lissajous`: its mean load error and its reference p_d at each 1 ms step."""
    out = tmp_path_factory.mktemp("run")
    subprocess.run([str(QSLS), "run", "sim-lissajous", "--out", str(out)], check=True, capture_output=True)
    summary = json.loads((out / "summary.json").read_text())
    data = np.genfromtxt(out / "timeseries.csv", delimiter=",", names=True)
    p_d = np.stack([data[f"p_d_{c}_m"] for c in "xyz"], axis=1)
    return summary["mean_load_error_m"], data["t_s"], p_d


def mean_error(t, p_load, t_ref, p_d):
    """Mean |p_L - p_d| over the window, the plant's load path at the times t."""
    idx = np.rint(t / 1e-3).astype(int)
    keep = (t >= WINDOW[0] - 1e-9) & (t <= WINDOW[1] + 1e-9) & (idx < len(t_ref))
    assert np.allclose(t_ref[idx[keep]], t[keep])
    return float(np.mean(np.linalg.norm(p_load[keep] - p_d[idx[keep]], axis=1)))


def test_plant_fmu_validates_and_exports_exactly_the_34_functions(tmp_path):
    assert validate_fmu(str(PLANT)) == []
    with zipfile.ZipFile(PLANT) as z:
        z.extractall(tmp_path)
    so = tmp_path / "binaries/linux64/QslsPlant.so"
    nm = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True)
    names = {line.split()[-1] for line in nm.stdout.splitlines() if line.strip()}
    assert names == set(FMI2_CS), sorted(names ^ set(FMI2_CS))
    # MuJoCo rides inside, found through $ORIGIN and nothing else
    assert (tmp_path / "binaries/linux64/libmujoco.so.3.17.0").exists()
    dyn = subprocess.run(["readelf", "-d", str(so)], capture_output=True, text=True, check=True).stdout
    assert "[$ORIGIN]" in dyn and "libmujoco.so.3.17.0" in dyn, dyn


def test_ssp_run_by_libcosim_is_within_1_percent_of_qsls_run(qsls_lissajous):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    log_output_level(CosimLogLevel.ERROR)
    ours, t_ref, p_d = qsls_lissajous
    ex = CosimExecution.from_ssp_file(str(SSP), step_size=1_000_000)  # 1 ms, in nanoseconds
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    plant = ex.slave_index_from_instance_name("plant")
    refs = {v.name.decode(): v.reference for v in ex.slave_variables(plant)}
    pos = [refs[f"load.position[{i}]"] for i in (1, 2, 3)]
    steps = int(WINDOW[1] / 1e-3)
    path = np.zeros((steps, 3))
    for k in range(steps):
        assert ex.step()
        path[k] = obs.last_real_values(plant, pos)  # the load at (k + 1) ms
    t = (np.arange(steps) + 1) * 1e-3
    theirs = mean_error(t, path, t_ref, p_d)
    print(f"\nsim-lissajous mean load error: libcosim {theirs:.6e} m, qsls run {ours:.6e} m "
          f"({(theirs / ours - 1) * 100:+.3f} %)")
    assert abs(theirs / ours - 1) < 0.01


def test_ssp_run_by_fmpy_simulate_ssp_is_within_1_percent_of_qsls_run(qsls_lissajous, tmp_path):
    ours, t_ref, p_d = qsls_lissajous
    with zipfile.ZipFile(SSP) as z:
        z.extract("resources/sim-lissajous.ssv", tmp_path)
    params = read_ssv(str(tmp_path / "resources/sim-lissajous.ssv"))
    r = simulate_ssp(str(SSP), stop_time=WINDOW[1], step_size=1e-3, parameter_set=params)
    # fmpy records, at each time t, the connectors after the step from t: the load at t + 1 ms
    path = np.stack([r[f"plant.load.position[{i}]"] for i in (1, 2, 3)], axis=1)
    t = r["time"] + 1e-3
    theirs = mean_error(t, path, t_ref, p_d)
    print(f"\nsim-lissajous mean load error: fmpy simulate_ssp {theirs:.6e} m, qsls run {ours:.6e} m "
          f"({(theirs / ours - 1) * 100:+.3f} %)")
    assert abs(theirs / ours - 1) < 0.01


LOAD_ONLY_INSIDE = r'''
import sys, pathlib
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
fmu = sys.argv[1]
md = read_model_description(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}
items = {i.name: int(i.value) for i in next(v for v in md.modelVariables if v.name == "plant.kind").declaredType.items}
d = extract(fmu, unzipdir=str(pathlib.Path(fmu).parent / "unzipped"))
f = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="QslsPlant", instanceName="p")
f.instantiate(); f.setupExperiment(startTime=0.0); f.enterInitializationMode()
f.setInteger([vr["plant.kind"]], [items["mujoco"]])
f.exitInitializationMode()
f.setReal([vr["command.thrust"]], [(0.21 + 0.05) * 9.81])
t = 0.0
for _ in range(100):
    f.doStep(currentCommunicationPoint=t, communicationStepSize=1e-3); t += 1e-3
z = f.getReal([vr["load.position[3]"]])[0]
maps = [l.split()[-1] for l in open("/proc/self/maps") if "libmujoco" in l]
print(sorted(set(maps))[0], z)
f.terminate(); f.freeInstance()
'''


def test_mujoco_plant_fmu_runs_with_no_mujoco_but_the_one_inside_it(tmp_path):
    alone = tmp_path / "empty"
    alone.mkdir()
    shutil.copy(PLANT, alone / "QslsPlant.fmu")
    # no library path of any kind; the interpreter is the venv's (fmpy, no MuJoCo on its path)
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}
    out = subprocess.run([sys.executable, "-c", LOAD_ONLY_INSIDE, str(alone / "QslsPlant.fmu")],
                         env=env, capture_output=True, text=True, cwd=alone)
    assert out.returncode == 0, out.stderr
    lib, z = out.stdout.split()
    print(f"\nlibmujoco loaded from {lib}; load z after 0.1 s at hover thrust {z} m")
    assert lib.startswith(str(alone / "unzipped")), lib
    assert abs(float(z) + 1.0) < 1e-3


class Captured:
    """The plant FMU in fmpy with a logger that keeps every line."""

    def __init__(self, tmp_path, name):
        self.lines = []
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(self._log)
        addLoggerProxy(ctypes.byref(self.callbacks))
        md = read_model_description(str(PLANT))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        d = extract(str(PLANT), str(tmp_path / name))
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="QslsPlant", instanceName=name)
        self.fmu.instantiate(callbacks=self.callbacks)
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()

    def _log(self, env, name, status, category, message):
        self.lines.append(message.decode())

    def expect(self, needle, call, *args):
        with pytest.raises(FMICallException) as e:
            call(*args)
        assert e.value.status == 3, e.value
        assert needle in "\n".join(self.lines), self.lines


@pytest.mark.parametrize("case", ["nan-command", "zero-step", "zero-mass", "negative-length", "unknown-kind", "tiny-plant-step",
                                  "huge-yaw", "far-load", "huge-step"])
def test_bad_input_to_the_plant_fmu_is_an_error_with_a_log_line_and_the_host_lives(tmp_path, case):
    c = Captured(tmp_path, case)
    f, vr = c.fmu, c.vr
    if case == "zero-mass":
        c.expect("model.m_q = 0 is outside its admissible range (0, 1000] kg", f.setReal, [vr["model.m_q"]], [0.0])
    elif case == "negative-length":
        c.expect("model.ell = -0.6 is outside its admissible range (0, 100] m", f.setReal, [vr["model.ell"]], [-0.6])
    elif case == "unknown-kind":
        c.expect("plant.kind = 3 is not a plant (0 analytic, 1 mujoco, 2 rigid)", f.setInteger, [vr["plant.kind"]], [3])
    elif case == "tiny-plant-step":
        # a step that would never reach the end of a doStep: refused when set, by name
        c.expect("plant.dt = 1e-300 is outside its admissible range [1e-6, 1] s", f.setReal, [vr["plant.dt"]], [1e-300])
    elif case == "huge-yaw":
        # its attitude would not be finite (this call used to never return)
        c.expect("initial.yaw = -1e308 is outside its admissible range [-1000, 1000] rad", f.setReal,
                 [vr["initial.yaw"]], [-1e308])
    elif case == "far-load":
        c.expect("initial.load_position[1] = 1e308 is outside its admissible range [-10000, 10000] m", f.setReal,
                 [vr["initial.load_position[1]"]], [1e308])
    else:
        f.exitInitializationMode()
        if case == "nan-command":
            c.expect("command.body_rates[2] = NaN is not finite", f.setReal, [vr["command.body_rates[2]"]], [float("nan")])
        elif case == "huge-step":
            # 1e7 plant steps in one call: refused at once, not flown for minutes
            c.expect("needs 1e7 steps of plant.dt = 0.001 s; at most 1e6", f.doStep, 0.0, 1e4)
        else:
            c.expect("communicationStepSize must be positive", f.doStep, 0.0, 0.0)
    # the host lives: a fresh instance works
    fresh = Captured(tmp_path, case + "-fresh")
    fresh.fmu.exitInitializationMode()
    fresh.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    assert np.isfinite(fresh.fmu.getReal([fresh.vr["load.position[3]"]])[0])
