"""The FMU through real importers: fmpy (validate, simulate_fmu, FMU2Slave) and a C host.

The closed-loop tests fly an analytic plant written here in numpy from the paper's eqs (3)-(5),
independently of the Rust plant, and compare with the Rust runner.
"""
import ctypes
import json
import pathlib
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu, extract
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.logging import addLoggerProxy
from fmpy.validation import validate_fmu

from conftest import QSLS, ROOT

M_Q, M_L, ELL, G = 0.21, 0.05, 0.6, 9.81
E3 = np.array([0.0, 0.0, 1.0])
FMI2_CS = """fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate fmi2Reset fmi2GetReal
fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger fmi2SetBoolean fmi2SetString
fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize fmi2SerializeFMUstate
fmi2DeSerializeFMUstate fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus
fmi2GetStringStatus""".split()


def vrs(fmu_path):
    md = read_model_description(fmu_path)
    return md, {v.name: v.valueReference for v in md.modelVariables}


def test_fmpy_validate_reports_no_problems(fmu_path):
    assert validate_fmu(fmu_path) == []
    out = subprocess.run([str(pathlib.Path(__import__("sys").executable).parent / "fmpy"), "validate", fmu_path],
                         capture_output=True, text=True)
    assert out.returncode == 0 and "No problems found" in out.stdout, out.stdout + out.stderr


def test_exported_symbols_are_exactly_the_34_fmi2_cs_functions(fmu_path, tmp_path):
    with zipfile.ZipFile(fmu_path) as z:
        z.extract("binaries/linux64/QslsUdeController.so", tmp_path)
    so = tmp_path / "binaries/linux64/QslsUdeController.so"
    nm = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True)
    names = {line.split()[-1] for line in nm.stdout.splitlines() if line.strip()}
    assert names == set(FMI2_CS), sorted(names ^ set(FMI2_CS))


def test_simulate_fmu_with_an_input_array_holds_the_static_hover_thrust(fmu_path):
    md, vr = vrs(fmu_path)
    t = np.arange(0.0, 0.5001, 0.001)
    names = ["load.position[3]", "quad.position[3]"]
    inputs = np.zeros(len(t), dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
    inputs["time"] = t
    inputs["load.position[3]"] = -1.0
    inputs["quad.position[3]"] = -1.0 - ELL
    res = simulate_fmu(fmu_path, stop_time=0.5, step_size=0.001, input=inputs,
                       start_values={"trajectory.kind": 0, "trajectory.offset[3]": -1.0},
                       output=["command.thrust", "command.body_rates[1]", "diagnostics.e_p_norm", "diagnostics.samples"])
    # load exactly at the hover point, cable vertical: the static equilibrium T = (m_Q + m_L) g
    assert np.all(np.abs(res["command.thrust"] - (M_Q + M_L) * G) < 1e-9)
    assert np.all(res["diagnostics.e_p_norm"] == 0.0)
    assert np.all(np.abs(res["command.body_rates[1]"]) < 1e-12)
    assert res["diagnostics.samples"][-1] == 500


def skew(a):
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def expm_so3(phi):
    th = np.linalg.norm(phi)
    k = skew(phi)
    if th < 1e-9:
        return np.eye(3) + k + k @ k / 2.0
    return np.eye(3) + np.sin(th) / th * k + (1.0 - np.cos(th)) / th**2 * k @ k


def quaternion(r):
    """[w, x, y, z] of a rotation matrix (Shepperd's method)."""
    tr = np.trace(r)
    if tr > 0:
        s = 2.0 * np.sqrt(tr + 1.0)
        return np.array([0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s])
    i = int(np.argmax(np.diag(r)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * np.sqrt(1.0 + r[i, i] - r[j, j] - r[k, k])
    q = np.zeros(4)
    q[0] = (r[k, j] - r[j, k]) / s
    q[1 + i] = 0.25 * s
    q[1 + j] = (r[j, i] + r[i, j]) / s
    q[1 + k] = (r[k, i] + r[i, k]) / s
    return q


class PaperPlant:
    """Eqs (3)-(5): m_Q v̇_Q = -T r - T_L n + m_Q g e3 + d_Q, m_L v̇_L = T_L n + m_L g e3 + d_L,
    Ṙ = R S(ω_Q); e3 down. RK4 in Cartesian coordinates, R by its exact exponential."""

    def __init__(self):
        self.p_l = np.array([0.5, 0.0, -1.0])
        self.p_q = self.p_l + np.array([0.0, 0.0, -ELL])
        self.v_l = np.zeros(3)
        self.v_q = np.zeros(3)
        self.r = np.eye(3)

    def accel(self, p_q, p_l, v_q, v_l, thrust, r_axis, d_l, d_q):
        n = (p_q - p_l) / ELL
        w = np.cross(n, v_q - v_l) / ELL
        t_l = M_L / (M_L + M_Q) * (M_Q * ELL * w @ w - (thrust * r_axis - d_q + M_Q / M_L * d_l) @ n)
        a_q = (-thrust * r_axis - t_l * n + M_Q * G * E3 + d_q) / M_Q
        a_l = (t_l * n + M_L * G * E3 + d_l) / M_L
        return a_q, a_l

    def step(self, thrust, rates, h, d_l, d_q):
        half = expm_so3(rates * h / 2)
        r0, rh, r1 = self.r @ E3, self.r @ half @ E3, self.r @ half @ half @ E3
        y = np.concatenate([self.p_q, self.p_l, self.v_q, self.v_l])

        def f(y, r_axis):
            a_q, a_l = self.accel(y[0:3], y[3:6], y[6:9], y[9:12], thrust, r_axis, d_l, d_q)
            return np.concatenate([y[6:9], y[9:12], a_q, a_l])

        k1 = f(y, r0)
        k2 = f(y + h / 2 * k1, rh)
        k3 = f(y + h / 2 * k2, rh)
        k4 = f(y + h * k3, r1)
        y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        self.p_q, self.p_l, self.v_q, self.v_l = y[0:3], y[3:6], y[6:9], y[9:12]
        self.r = self.r @ half @ half


class Brownian:
    """Sec. VI: ḋ = (-d + a ⊙ w) ⊙ β, w Gaussian with variance 1e-3 per 1 ms sample, held."""

    def __init__(self, seed):
        self.rng = np.random.default_rng(seed)
        self.decay = np.exp(-np.array([16.5, 15.0, 19.0]) * 1e-3)
        self.d_l, self.d_q = np.zeros(3), np.zeros(3)

    def step(self):
        w = self.rng.normal(0.0, np.sqrt(1e-3), 6)
        u_l, u_q = np.array([1.6, 1.5, 2.2]) * w[:3], np.array([3.2, 3.0, 4.4]) * w[3:]
        self.d_l = self.d_l * self.decay + u_l * (1 - self.decay)
        self.d_q = self.d_q * self.decay + u_q * (1 - self.decay)


def item(fmu_path, variable, name):
    """The value of the item `name` of the enumeration variable `variable`, read from the
    FMU's own modelDescription.xml (its <TypeDefinitions>)."""
    md = read_model_description(fmu_path)
    v = next(v for v in md.modelVariables if v.name == variable)
    assert v.type == "Enumeration", f"{variable} is {v.type}"
    return next(int(i.value) for i in v.declaredType.items if i.name == name)


def fly(fmu_path, tmp_path, seconds, disturbance_seed=None, law="ude", reals=None, watch=()):
    """The FMU (FMU2Slave) flying the numpy plant on the Lissajous at 0.5 m/s, at 1 kHz,
    with `controller.law` = the item called `law`, the parameters `reals` (name: value) set, and
    the outputs `watch` read after each step (into `fly.watched`, one row a step)."""
    md, vr = vrs(fmu_path)
    unzipdir = extract(fmu_path, str(tmp_path / "unzipped"))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName="closed-loop")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setInteger([vr["controller.law"]], [item(fmu_path, "controller.law", law)])
    for name, value in (reals or {}).items():
        fmu.setReal([vr[name]], [value])
    watch_vr = [vr[n] for n in watch]
    fly.watched = []
    names = [f"{b}[{i}]" for b in ["load.position", "load.velocity", "quad.position", "quad.velocity"] for i in (1, 2, 3)]
    names += [f"quad.attitude[{i}]" for i in (1, 2, 3, 4)]
    in_vr = [vr[n] for n in names]
    out_vr = [vr["command.thrust"]] + [vr[f"command.body_rates[{i}]"] for i in (1, 2, 3)] + [vr["diagnostics.e_p_norm"]]
    plant, dist = PaperPlant(), (Brownian(disturbance_seed) if disturbance_seed is not None else None)

    def inputs():
        return list(np.concatenate([plant.p_l, plant.v_l, plant.p_q, plant.v_q, quaternion(plant.r)]))

    fmu.setReal(in_vr, inputs())
    fmu.exitInitializationMode()
    h, errors = 1e-3, []
    steps = int(round(seconds / h))
    for k in range(steps):
        t = k * h
        fmu.setReal(in_vr, inputs())
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        out = fmu.getReal(out_vr)
        errors.append((t, out[4]))
        if watch_vr:
            fly.watched.append(fmu.getReal(watch_vr))
        d_l, d_q = (dist.d_l, dist.d_q) if dist else (np.zeros(3), np.zeros(3))
        plant.step(out[0], np.array(out[1:4]), h, d_l, d_q)
        if dist:
            dist.step()
    fmu.terminate()
    fmu.freeInstance()
    return np.array(errors), plant


def rust_run(scenario, tmp_path, *sets):
    out = tmp_path / scenario
    args = [str(QSLS), "run", scenario, "--out", str(out)]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, capture_output=True)
    return json.loads((out / "summary.json").read_text())


def window_mean(errors, a, b):
    t = errors[:, 0]
    return float(errors[(t >= a) & (t <= b), 1].mean())


def test_fmpy_closed_loop_without_disturbance_converges_like_the_rust_run(fmu_path, tmp_path):
    errors, plant = fly(fmu_path, tmp_path, 60.0)
    ours = window_mean(errors, 20.0, 60.0)
    rust = rust_run("sim-lissajous-nodist", tmp_path)["mean_load_error_m"]
    print(f"\nsim-lissajous-nodist mean load error [20, 60] s: fmpy + numpy plant {ours:.4e} m, Rust runner {rust:.4e} m")
    assert ours < 1e-4 and errors[-1, 1] < 1e-3
    assert abs(ours / rust - 1.0) < 0.05
    assert abs(np.linalg.norm(plant.p_q - plant.p_l) - ELL) < 1e-6


def test_the_fmus_load_estimates_converge_on_a_plant_other_than_it_was_told(fmu_path, tmp_path):
    # told 0.03 kg and 0.65 m; the numpy plant has 0.05 kg and 0.6 m
    fly(fmu_path, tmp_path, 30.0, reals={"model.m_l": 0.03, "model.ell": 0.65},
        watch=("estimate.m_l", "estimate.ell", "estimate.ell_measured"))
    w = np.array(fly.watched)
    print(f"\nFMU estimates at 20 s: m_L {w[20000, 0]:.5f} kg, l {w[20000, 1]:.6f} m (measured: {w[20000, 2]})")
    assert w[0, 0] == 0.03 and w[0, 2] == 0.0
    assert abs(w[20000, 0] - 0.05) < 0.05 * 0.05
    assert abs(w[20000, 1] - ELL) < 1e-3 and w[20000, 2] == 1.0


def test_fmpy_geometric_law_without_disturbance_converges_like_the_rust_run(fmu_path, tmp_path):
    errors, _ = fly(fmu_path, tmp_path, 60.0, law="geometric")
    ours = window_mean(errors, 20.0, 60.0)
    rust = rust_run("sim-lissajous-nodist", tmp_path, 'controller.kind="geometric"')
    assert rust["controller"] == "geometric"
    rust = rust["mean_load_error_m"]
    print(f"\ngeometric, sim-lissajous-nodist mean load error [20, 60] s: fmpy + numpy plant {ours:.4e} m, Rust runner {rust:.4e} m")
    assert ours < 1e-4
    assert abs(ours / rust - 1.0) < 0.05


def test_fmpy_closed_loop_with_disturbance_is_within_the_papers_error(fmu_path, tmp_path):
    errors, _ = fly(fmu_path, tmp_path, 60.0, disturbance_seed=1)
    ours = window_mean(errors, 20.0, 60.0)
    rust = rust_run("sim-lissajous", tmp_path)["mean_load_error_m"]
    print(f"\nsim-lissajous mean load error [20, 60] s: fmpy + numpy plant {ours:.4f} m, Rust runner {rust:.4f} m")
    assert ours <= 0.019
    assert 0.5 < ours / rust < 2.0  # different random sequences, same disturbance statistics


class Captured:
    """An FMU2Slave with a logger that keeps the messages."""

    def __init__(self, fmu_path, tmp_path, name="bad"):
        md, self.vr = vrs(fmu_path)
        self.lines = []
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(self._log)
        self.callbacks.allocateMemory = ctypes.cast(None, type(self.callbacks.allocateMemory))
        self.callbacks.freeMemory = ctypes.cast(None, type(self.callbacks.freeMemory))
        addLoggerProxy(ctypes.byref(self.callbacks))
        unzipdir = extract(fmu_path, str(tmp_path / name))
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="QslsUdeController", instanceName=name)
        self.md = md

    def _log(self, env, name, status, category, message):
        self.lines.append((status, category.decode(), message.decode()))

    def start(self):
        self.fmu.instantiate(callbacks=self.callbacks)
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.setReal([self.vr["quad.position[3]"], self.vr["load.position[3]"]], [-1.6, -1.0])
        self.fmu.exitInitializationMode()

    def expect(self, status, needle, call, *args, **kw):
        with pytest.raises(FMICallException) as e:
            call(*args, **kw)
        assert e.value.status == status, e.value
        text = "\n".join(m for _, _, m in self.lines)
        assert needle in text, text


@pytest.mark.parametrize("case", ["nan-input", "zero-mass", "zero-step", "time-mismatch", "unknown-vr",
                                  "fixed-after-init", "out-of-order", "zero-quaternion", "tiny-period", "huge-step"])
def test_bad_input_through_fmpy_returns_a_clear_status_and_the_host_lives(fmu_path, tmp_path, case):
    c = Captured(fmu_path, tmp_path, case)
    f, vr = c.fmu, c.vr
    if case == "zero-mass":
        f.instantiate(callbacks=c.callbacks)
        f.enterInitializationMode()
        c.expect(3, "model.m_l = 0 is outside its admissible range (0, 1000] kg", f.setReal, [vr["model.m_l"]], [0.0])
    elif case == "tiny-period":
        # a period no flight computer has: refused when set, by name
        f.instantiate(callbacks=c.callbacks)
        f.enterInitializationMode()
        c.expect(3, "control.period = 1e-300 is outside its admissible range [1e-6, 1000] s", f.setReal,
                 [vr["control.period"]], [1e-300])
    elif case == "out-of-order":
        f.instantiate(callbacks=c.callbacks)
        c.expect(3, "illegal call sequence", f.doStep, currentCommunicationPoint=0.0, communicationStepSize=1e-3)
        c.start()  # the instance is still usable
        f.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    else:
        c.start()
        f.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
        if case == "nan-input":
            c.expect(3, "load.velocity[2] = NaN is not finite", f.setReal, [vr["load.velocity[2]"]], [float("nan")])
        elif case == "zero-step":
            c.expect(3, "must be positive", f.doStep, currentCommunicationPoint=1e-3, communicationStepSize=0.0)
        elif case == "huge-step":
            # 1e7 samples in one call: refused at once, not flown for minutes
            c.expect(3, "needs 1e7 steps of control.period = 0.001 s; at most 1e6", f.doStep,
                     currentCommunicationPoint=1e-3, communicationStepSize=1e4)
        elif case == "time-mismatch":
            c.expect(3, "does not match", f.doStep, currentCommunicationPoint=0.5, communicationStepSize=1e-3)
        elif case == "unknown-vr":
            c.expect(3, "unknown value reference 4242", f.getReal, [4242])
        elif case == "fixed-after-init":
            c.expect(3, "fixed parameter", f.setReal, [vr["model.ell"]], [0.48])
        elif case == "zero-quaternion":
            f.setReal([vr[f"quad.attitude[{i}]"] for i in (1, 2, 3, 4)], [0.0, 0.0, 0.0, 0.0])
            c.expect(2, "not a rotation", f.doStep, currentCommunicationPoint=1e-3, communicationStepSize=1e-3)
            assert f.getRealStatus(2) == pytest.approx(1e-3)  # fmi2LastSuccessfulTime
            assert f.getBooleanStatus(3) is False or f.getBooleanStatus(3) == 0  # fmi2Terminated
    f.reset()  # every case can be recovered from
    f.freeInstance()


def test_a_c_host_compiled_against_fmpys_headers_runs_the_fmu(fmu_path, tmp_path):
    import fmpy
    headers = pathlib.Path(fmpy.__file__).parent / "c-code"
    exe = tmp_path / "host"
    subprocess.run(["gcc", "-std=c99", "-Wall", "-Werror", "-I", str(headers), str(ROOT / "tests/c_host/host.c"),
                    "-ldl", "-o", str(exe)], check=True)
    unzipdir = pathlib.Path(extract(fmu_path, str(tmp_path / "unzipped")))
    md, vr = vrs(fmu_path)
    env = {"VR_KIND": vr["trajectory.kind"], "VR_OFFSET_Z": vr["trajectory.offset[3]"], "VR_LOAD_Z": vr["load.position[3]"],
           "VR_QUAD_Z": vr["quad.position[3]"], "VR_THRUST": vr["command.thrust"], "VR_SAMPLES": vr["diagnostics.samples"]}
    run = subprocess.run([str(exe), str(unzipdir / "binaries/linux64/QslsUdeController.so"), md.guid,
                          (unzipdir / "resources").as_uri(), "2000"],
                         env={k: str(v) for k, v in env.items()}, capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    fields = dict(kv.split("=") for kv in run.stdout.split())
    assert fields["version"] == "2.0"
    assert abs(float(fields["thrust"]) - (M_Q + M_L) * G) < 1e-9
    assert fields["samples"] == "2000" and fields["errors"] == "0"
