"""The FMI 3.0 FMUs through fmpy (validate, FMU3Slave): the functions they export, the closed
loop against the FMI 2.0 pair, bad inputs, states."""
import ctypes
import pathlib
import re
import subprocess
import zipfile

import numpy as np
import pytest
import fmpy
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.ssp.ssd import read_ssv
from fmpy.validation import validate_fmu

from conftest import ROOT

FMUS = ROOT / "target" / "fmu"
CONTROLLER = {2: FMUS / "QslsUdeController.fmu", 3: FMUS / "QslsUdeController-fmi3.fmu"}
PLANT = {2: FMUS / "QslsPlant.fmu", 3: FMUS / "QslsPlant-fmi3.fmu"}
SSP_RESOURCES = ROOT / "target" / "fmu-ssp-resources"
H = 1e-3  # the communication step [s]

# Every function FMI 3.0 defines: the typedefs of the fmi3FunctionTypes.h fmpy ships.
HEADER = pathlib.Path(fmpy.__file__).parent / "c-code" / "fmi3FunctionTypes.h"
FMI3 = sorted(set(re.findall(r"\b(fmi3\w+)TYPE\b", HEADER.read_text())))


@pytest.fixture(scope="module")
def fmus():
    for p in list(CONTROLLER.values()) + list(PLANT.values()):
        if not p.exists():
            pytest.fail(f"{p} is missing: run `make fmu` (make test does)")


@pytest.mark.parametrize("which", ["controller", "plant"])
def test_fmi3_fmu_validates_and_exports_exactly_the_fmi3_functions(fmus, which, tmp_path):
    fmu = (CONTROLLER if which == "controller" else PLANT)[3]
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu))
    assert md.fmiVersion == "3.0" and md.coSimulation is not None
    with zipfile.ZipFile(fmu) as z:
        z.extractall(tmp_path)
    so = tmp_path / "binaries" / "x86_64-linux" / f"{md.coSimulation.modelIdentifier}.so"
    nm = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True)
    names = {line.split()[-1] for line in nm.stdout.splitlines() if line.strip()}
    assert len(FMI3) == 75, FMI3
    assert names == set(FMI3), sorted(names ^ set(FMI3))


class Slave:
    """One FMU of either standard in fmpy, its log kept, values set and got by name."""

    def __init__(self, path, standard, name, tmp):
        self.lines = []
        self.standard = standard
        md = read_model_description(str(path))
        self.var = {v.name: v for v in md.modelVariables}
        # FMI 3: the vectors are arrays; an element `name[i]` is (its array, i - 1)
        self.element = {}
        for v in md.modelVariables:
            if v.dimensions:
                n = int(v.dimensions[0].start)
                for i in range(n):
                    self.element[f"{v.name}[{i + 1}]"] = (v, i, n)
        d = extract(str(path), str(tmp / f"{name}-{standard}"))
        ident = md.coSimulation.modelIdentifier
        if standard == 2:
            from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
            from fmpy.logging import addLoggerProxy
            self.callbacks = fmi2CallbackFunctions()
            self.callbacks.logger = fmi2CallbackLoggerTYPE(lambda env, n, s, c, m: self.lines.append(m.decode()))
            addLoggerProxy(ctypes.byref(self.callbacks))
            self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=ident, instanceName=name)
            self.fmu.instantiate(callbacks=self.callbacks)
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
        else:
            self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=ident, instanceName=name)
            self.fmu.instantiate(logMessage=lambda env, s, c, m: self.lines.append(m.decode()))
            self.fmu.enterInitializationMode(startTime=0.0)

    def set(self, names, values):
        if self.standard == 3:
            # an array is written whole: its current value with these elements replaced
            arrays, rest = {}, []
            for n, x in zip(names, values):
                if n in self.element:
                    v, i, size = self.element[n]
                    if v.name not in arrays:
                        arrays[v.name] = (v, list(self.fmu.getFloat64([v.valueReference], size)))
                    arrays[v.name][1][i] = x
                else:
                    rest.append((n, x))
            for v, xs in arrays.values():
                self.fmu.setFloat64([v.valueReference], xs)
            names, values = [n for n, _ in rest], [x for _, x in rest]
        by_type = {}
        for n, x in zip(names, values):
            by_type.setdefault(self.var[n].type, []).append((self.var[n].valueReference, x))
        for t, pairs in by_type.items():
            vrs, xs = [p[0] for p in pairs], [p[1] for p in pairs]
            if self.standard == 2:
                (self.fmu.setReal if t == "Real" else self.fmu.setInteger)(vrs, xs if t == "Real" else [int(x) for x in xs])
            elif t == "Float64":
                self.fmu.setFloat64(vrs, xs)
            elif t == "Enumeration":
                self.fmu.setInt64(vrs, [int(x) for x in xs])
            else:
                self.fmu.setInt32(vrs, [int(x) for x in xs])

    def get(self, names):
        if self.standard == 2:
            return self.fmu.getReal([self.var[n].valueReference for n in names])
        out = []
        for n in names:
            if n in self.element:
                v, i, size = self.element[n]
                out.append(self.fmu.getFloat64([v.valueReference], size)[i])
            else:
                out.append(self.fmu.getFloat64([self.var[n].valueReference])[0])
        return out

    def step(self, t, h):
        return self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)


MEASURED = [f"{b}.{q}[{i}]" for b, q in [("load", "position"), ("load", "velocity"), ("quad", "position"), ("quad", "velocity")]
            for i in (1, 2, 3)] + [f"quad.attitude[{i}]" for i in (1, 2, 3, 4)]
COMMAND = ["command.thrust"] + [f"command.body_rates[{i}]" for i in (1, 2, 3)]
LOAD = [f"load.position[{i}]" for i in (1, 2, 3)]


def parameters(ssv):
    return [(p.name, float(p.value)) for p in read_ssv(str(ssv)).parameters]


def fly(standard, seconds, tmp, scenario="sim-lissajous"):
    """Controller and plant FMUs of one standard in a loop at 1 ms, sim-lissajous's parameter
    sets (the SSP's); the load's path."""
    res = tmp / "ssp"
    if not res.exists():
        with zipfile.ZipFile(FMUS / "qsls-closed-loop.ssp") as z:
            z.extractall(res)
    plant = Slave(PLANT[standard], standard, "plant", tmp)
    ctrl = Slave(CONTROLLER[standard], standard, "controller", tmp)
    for s, part in [(plant, "plant"), (ctrl, "controller")]:
        names, values = zip(*parameters(res / "resources" / f"{scenario}.{part}.ssv"))
        s.set(names, values)
    plant.fmu.exitInitializationMode()
    ctrl.set(MEASURED, plant.get(MEASURED))
    ctrl.fmu.exitInitializationMode()
    path = []
    for k in range(int(round(seconds / H))):
        t = k * H
        ctrl.set(MEASURED, plant.get(MEASURED))
        ctrl.step(t, H)
        plant.set(COMMAND, ctrl.get(COMMAND))
        plant.step(t, H)
        path.append(plant.get(LOAD))
    return np.array(path)


def test_fmi3_closed_loop_flies_the_fmi2_load_path_bit_for_bit(fmus, tmp_path):
    a = fly(2, 10.0, tmp_path / "a")
    b = fly(3, 10.0, tmp_path / "b")
    assert np.all(np.isfinite(a)) and np.ptp(a[:, 0]) > 0.1  # it flies the figure
    assert np.array_equal(a, b), np.max(np.abs(a - b))


# The FMI 2 plant FMU's bad inputs (test_closed_loop.py) and their log lines, through FMI 3.
BAD = {
    "zero-mass": ("model.m_q = 0 is outside its admissible range (0, 1000] kg", "model.m_q", 0.0),
    "negative-length": ("model.ell = -0.6 is outside its admissible range (0, 100] m", "model.ell", -0.6),
    "tiny-plant-step": ("plant.dt = 1e-300 is outside its admissible range [1e-6, 1] s", "plant.dt", 1e-300),
    "huge-yaw": ("initial.yaw = -1e308 is outside its admissible range [-1000, 1000] rad", "initial.yaw", -1e308),
    "far-load": ("initial.load_position[1] = 1e308 is outside its admissible range [-10000, 10000] m",
                 "initial.load_position[1]", 1e308),
}


@pytest.mark.parametrize("case", sorted(BAD) + ["nan-command", "zero-step", "huge-step", "unknown-kind"])
def test_fmi3_bad_input_is_fmi3error_with_the_fmi2_log_line(fmus, tmp_path, case):
    lines = {}
    for standard in (2, 3):
        s = Slave(PLANT[standard], standard, case, tmp_path)
        if case in BAD:
            needle, name, value = BAD[case]
            call, args = s.set, ([name], [value])
        elif case == "unknown-kind":
            needle = "plant.kind = 3 is not a plant (0 analytic, 1 mujoco, 2 rigid)"
            call, args = s.set, (["plant.kind"], [3])
        else:
            s.fmu.exitInitializationMode()
            if case == "nan-command":
                needle = "command.body_rates[2] = NaN is not finite"
                call, args = s.set, (["command.body_rates[2]"], [float("nan")])
            elif case == "huge-step":
                needle = "needs 1e7 steps of plant.dt = 0.001 s; at most 1e6"
                call, args = s.step, (0.0, 1e4)
            else:
                needle = "communicationStepSize must be positive"
                call, args = s.step, (0.0, 0.0)
        with pytest.raises(FMICallException) as e:
            call(*args)
        assert e.value.status == 3, e.value
        text = "\n".join(s.lines)
        assert needle in text, s.lines
        # the same line but for the standard's function names
        lines[standard] = [line for line in s.lines if needle in line][0]
    assert lines[3] == lines[2].replace("fmi2", "fmi3").replace("fmi3SetReal", "fmi3SetFloat64").replace(
        "fmi3SetInteger", "fmi3SetInt64" if case == "unknown-kind" else "fmi3SetInt32"), lines


def test_fmi3_state_restored_continues_bit_for_bit_and_an_fmi2_state_is_refused_by_name(fmus, tmp_path):
    runs = {}
    for standard in (2, 3):
        s = Slave(PLANT[standard], standard, "state", tmp_path)
        s.fmu.exitInitializationMode()
        s.set(COMMAND, [2.6, 0.1, -0.05, 0.0])
        for k in range(100):
            s.step(k * H, H)
        state = s.fmu.getFMUState()
        blob = s.fmu.serializeFMUState(state)
        ahead = []
        for k in range(100, 200):
            s.step(k * H, H)
            ahead.append(s.get(LOAD))
        restored = s.fmu.deserializeFMUState(blob)
        s.fmu.setFMUState(restored)
        again = []
        for k in range(100, 200):
            s.step(k * H, H)
            again.append(s.get(LOAD))
        assert np.array_equal(np.array(ahead), np.array(again))
        runs[standard] = (s, blob, np.array(ahead))
    assert np.array_equal(runs[2][2], runs[3][2])
    fmi3, fmi2_blob = runs[3][0], runs[2][1]
    with pytest.raises(FMICallException) as e:
        fmi3.fmu.deserializeFMUState(fmi2_blob)
    assert e.value.status == 3
    assert "a state of the FMI 2.0 FMU: this FMI 3.0 FMU reads only its own states" in "\n".join(fmi3.lines), fmi3.lines


def fmi3_line(line2):
    """An FMI 2 log line as the FMI 3 FMU writes it: the standard's function names."""
    return (line2.replace("fmi2", "fmi3").replace("fmi3SetReal", "fmi3SetFloat64")
            .replace("fmi3GetReal", "fmi3GetFloat64").replace("fmi3SetInteger", "fmi3SetInt32"))


# The controller FMU's bad inputs (test_fmu.py) and their log lines, through FMI 3.
@pytest.mark.parametrize("case", ["nan-input", "zero-mass", "zero-step", "time-mismatch", "unknown-vr",
                                  "fixed-after-init", "out-of-order", "zero-quaternion", "tiny-period", "huge-step"])
def test_fmi3_controller_bad_input_is_fmi3error_with_the_fmi2_log_line(fmus, tmp_path, case):
    lines = {}
    for standard in (2, 3):
        s = Slave(CONTROLLER[standard], standard, case, tmp_path)
        status = 3
        if case in ("zero-mass", "tiny-period"):
            needle, call, args = {
                "zero-mass": ("model.m_l = 0 is outside its admissible range (0, 1000] kg", s.set, (["model.m_l"], [0.0])),
                "tiny-period": ("control.period = 1e-300 is outside its admissible range [1e-6, 1000] s", s.set,
                                (["control.period"], [1e-300])),
            }[case]
        elif case == "out-of-order":
            # a step before initialisation ends
            needle, call, args = "illegal call sequence", s.step, (0.0, H)
        else:
            s.set(["quad.position[3]", "load.position[3]"], [-1.6, -1.0])
            s.fmu.exitInitializationMode()
            s.step(0.0, H)
            if case == "nan-input":
                needle, call, args = "load.velocity[2] = NaN is not finite", s.set, (["load.velocity[2]"], [float("nan")])
            elif case == "zero-step":
                needle, call, args = "must be positive", s.step, (H, 0.0)
            elif case == "huge-step":
                needle, call, args = "needs 1e7 steps of control.period = 0.001 s; at most 1e6", s.step, (H, 1e4)
            elif case == "time-mismatch":
                needle, call, args = "does not match", s.step, (0.5, H)
            elif case == "unknown-vr":
                getter = s.fmu.getReal if standard == 2 else s.fmu.getFloat64
                needle, call, args = "unknown value reference 4242", getter, ([4242],)
            elif case == "fixed-after-init":
                needle, call, args = "fixed parameter", s.set, (["model.ell"], [0.48])
            else:
                s.set([f"quad.attitude[{i}]" for i in (1, 2, 3, 4)], [0.0] * 4)
                needle, call, args, status = "not a rotation", s.step, (H, H), 2
        with pytest.raises(FMICallException) as e:
            call(*args)
        assert e.value.status == status, e.value
        hits = [line for line in s.lines if needle in line]
        assert hits, s.lines
        lines[standard] = hits[0]
        s.fmu.reset()  # every case can be recovered from
        s.fmu.freeInstance()
    assert lines[3] == fmi3_line(lines[2]), lines


def test_fmi3_do_step_reports_its_flags_and_debug_logging_knows_its_categories(fmus, tmp_path):
    from fmpy.fmi3 import fmi3Boolean, fmi3Float64
    s = Slave(CONTROLLER[3], 3, "flags", tmp_path)
    s.set(["quad.position[3]", "load.position[3]"], [-1.6, -1.0])
    s.fmu.exitInitializationMode()

    def raw_step(t, h):
        # the library's fmi3DoStep itself, so that a Discard's outputs can be read
        flags = [fmi3Boolean(True), fmi3Boolean(True), fmi3Boolean(True)]
        last = fmi3Float64(-1.0)
        status = s.fmu.dll.fmi3DoStep(s.fmu.component, ctypes.c_double(t), ctypes.c_double(h), fmi3Boolean(True),
                                      *[ctypes.byref(f) for f in flags], ctypes.byref(last))
        return status, [f.value for f in flags], last.value

    status, (event, terminate, early), last = raw_step(0.0, H)
    assert (status, event, terminate, early) == (0, False, False, False) and last == pytest.approx(H)
    # a law that cannot be evaluated: Discard, the simulation to end, the time it reached
    s.set([f"quad.attitude[{i}]" for i in (1, 2, 3, 4)], [0.0] * 4)
    status, (event, terminate, early), last = raw_step(H, H)
    assert (status, event, terminate, early) == (2, False, True, False) and last == pytest.approx(H)
    assert any("not a rotation" in line for line in s.lines), s.lines
    s.fmu.terminate()
    # an unknown log category is refused by name; the known ones are taken
    with pytest.raises(FMICallException):
        s.fmu.setDebugLogging(True, ["logNoSuchThing"])
    assert any("unknown log category 'logNoSuchThing'" in line for line in s.lines), s.lines
    s.fmu.reset()
    s.fmu.setDebugLogging(True, ["logEvents", "logStatusError"])
    s.fmu.freeInstance()


@pytest.mark.parametrize("which", ["controller", "plant"])
def test_fmi3_vectors_are_arrays_over_the_fmi2_scalars(fmus, which, tmp_path):
    md2 = read_model_description(str((CONTROLLER if which == "controller" else PLANT)[2]))
    md3 = read_model_description(str((CONTROLLER if which == "controller" else PLANT)[3]))
    size = {v.name: (int(v.dimensions[0].start) if v.dimensions else 1) for v in md3.modelVariables
            if v.causality != "independent"}
    # every FMI 2 scalar is one value of FMI 3, the vectors' elements in their arrays, in order
    names2 = [v.name for v in md2.modelVariables]
    names3 = [f"{n}[{i + 1}]" if size[n] > 1 or any(x == f"{n}[1]" for x in names2) else n
              for n in size for i in range(size[n])]
    assert names3 == names2
    arrays = {n: k for n, k in size.items() if k > 1 or f"{n}[1]" in names2}
    assert len(arrays) >= (14 if which == "controller" else 4), arrays
    if which == "controller":
        assert arrays["load.position"] == 3 and arrays["quad.attitude"] == 4
    s = Slave((CONTROLLER if which == "controller" else PLANT)[3], 3, "arrays", tmp_path)
    array = next(v for v in md3.modelVariables if v.dimensions)
    # an array is read whole under its first element's value reference; a later element's is none
    assert len(s.fmu.getFloat64([array.valueReference], int(array.dimensions[0].start))) == int(array.dimensions[0].start)
    with pytest.raises(FMICallException):
        s.fmu.getFloat64([array.valueReference + 1], 1)
    assert any("is an element of an array" in line for line in s.lines), s.lines
    with pytest.raises(FMICallException):
        s.fmu.getFloat64([array.valueReference], 1)
    assert any("nValues = 1, but the 1 variables asked have" in line for line in s.lines), s.lines
