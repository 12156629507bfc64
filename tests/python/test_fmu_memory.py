"""The four FMUs under real use: a design-of-experiments loop of `simulate_fmu` (load,
instantiate, free, unload, again and again) and of the closed-loop SSP keeps no memory; instances
in parallel threads give the sequential results to the bit; one instance flies 10^6 steps with
finite outputs and flat memory."""
import ctypes
import json
import math
import subprocess
import sys
import threading
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description

from conftest import ROOT
from fmu_memory import malloc_in_use_bytes, rss_bytes
from test_fmi3 import COMMAND, CONTROLLER, FMUS, LOAD, MEASURED, PLANT, Slave, fly, parameters

MEMORY = ROOT / "tests" / "python" / "fmu_memory.py"
SSP = FMUS / "qsls-closed-loop.ssp"
LIMIT = 1 << 20  # 1 MiB
# What is asserted is the memory the FMUs keep: the bytes malloc has handed out and not had back.
# Resident memory is printed beside it: it also holds the host's heap settling (fmpy's FMI 3
# loop, for one, fragments 1-2 MB of heap over its first hundred calls whatever the FMU, the same
# with the library held loaded all along), which no FMU can give back (docs/fmu.md). Before the
# tables were freed at unload, each FMU kept 50-125 KB a call: 15-37 MB over 300 calls.


def measured(args):
    out = subprocess.run([sys.executable, str(MEMORY), *map(str, args)], capture_output=True, text=True,
                         cwd=ROOT, timeout=600)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


@pytest.mark.parametrize("fmu", [CONTROLLER[2], PLANT[2], CONTROLLER[3], PLANT[3]], ids=lambda p: p.name)
def test_simulate_fmu_300_times_keeps_under_1_mb(fmu):
    if not fmu.exists():
        pytest.fail(f"{fmu} is missing: run `make fmu` (make test does)")
    r = measured([fmu, "--warmup", 20, "--calls", 300])
    kept, rss = r["malloc_growth_bytes"]["300"], r["growth_bytes"]["300"]
    print(f"\n{fmu.name}: 300 simulate_fmu calls after 20: {kept / 1024:+.0f} KB held, "
          f"resident {rss / 1024:+.0f} KB")
    assert kept < LIMIT, r


def test_the_closed_loop_ssp_simulated_50_times_keeps_under_1_mb(tmp_path):
    with zipfile.ZipFile(SSP) as z:
        z.extract("resources/sim-lissajous.ssv", tmp_path)
    r = measured([SSP, "--ssp", tmp_path / "resources/sim-lissajous.ssv", "--warmup", 5, "--calls", 50])
    kept, rss = r["malloc_growth_bytes"]["50"], r["growth_bytes"]["50"]
    print(f"\nsimulate_ssp 50 times after 5: {kept / 1024:+.0f} KB held, resident {rss / 1024:+.0f} KB")
    assert kept < LIMIT, r


SCENARIOS = ["sim-lissajous", "sim-line", "sim-lissajous-nodist", "sim-line-nodist"]


@pytest.mark.parametrize("standard", [2, 3])
def test_instances_in_parallel_threads_fly_the_sequential_paths_to_the_bit(standard, tmp_path):
    """Each thread flies its own controller and plant instance pair (another scenario each);
    two and four at once give exactly what each flies alone."""
    seconds = 2.0
    alone = {s: fly(standard, seconds, tmp_path / f"seq-{s}", s) for s in SCENARIOS}
    for n in (2, 4):
        paths, errors = {}, []

        def one(s):
            try:
                paths[s] = fly(standard, seconds, tmp_path / f"par{n}-{s}", s)
            except Exception as e:  # noqa: BLE001 (reported below)
                errors.append(e)

        threads = [threading.Thread(target=one, args=(s,)) for s in SCENARIOS[:n]]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        assert not errors, errors
        for s in SCENARIOS[:n]:
            assert np.all(np.isfinite(paths[s]))
            assert np.array_equal(paths[s], alone[s]), (n, s, np.max(np.abs(paths[s] - alone[s])))
    # the scenarios differ, so a crossed wire would show
    assert not np.array_equal(alone["sim-lissajous"], alone["sim-line"])


class Raw:
    """An FMU's values by value reference through fmpy's raw ctypes functions (fast enough for
    10^6 steps): `get(buf)` and `set(buf)` of a fixed list of value references."""

    def __init__(self, slave, names, standard):
        self.s, self.f, self.standard = slave, slave.fmu, standard
        if standard == 2:
            vrs = [slave.var[n].valueReference for n in names]
        else:  # whole arrays, in the order their elements come in `names`
            vrs = []
            for n in names:
                v = slave.element[n][0] if n in slave.element else slave.var[n]
                if v.valueReference not in vrs:
                    vrs.append(v.valueReference)
        self.vrs = (ctypes.c_uint32 * len(vrs))(*vrs)
        self.n = len(names)

    def buffer(self):
        return (ctypes.c_double * self.n)()

    def get(self, buf):
        if self.standard == 2:
            st = self.f.fmi2GetReal(self.f.component, self.vrs, len(self.vrs), buf)
        else:
            st = self.f.fmi3GetFloat64(self.f.component, self.vrs, len(self.vrs), buf, self.n)
        assert st == 0, st

    def set(self, buf):
        if self.standard == 2:
            st = self.f.fmi2SetReal(self.f.component, self.vrs, len(self.vrs), buf)
        else:
            st = self.f.fmi3SetFloat64(self.f.component, self.vrs, len(self.vrs), buf, self.n)
        assert st == 0, st


def raw_step(slave, standard, t, h):
    f = slave.fmu
    if standard == 2:
        return f.fmi2DoStep(f.component, t, h, 1)
    flags = [ctypes.c_bool(False) for _ in range(3)] + [ctypes.c_double(0.0)]
    return f.fmi3DoStep(f.component, t, h, True, *[ctypes.byref(x) for x in flags])


@pytest.mark.parametrize("standard", [2, 3])
def test_one_instance_pair_flies_a_million_steps_with_finite_outputs_and_flat_memory(standard, tmp_path):
    """The controller and the plant FMU in a loop at 1 ms for 1000 s (sim-lissajous's parameter
    sets): every output finite, and no memory taken between the 10^4th and the 10^6th step."""
    h, steps = 1e-3, 1_000_000
    with zipfile.ZipFile(SSP) as z:
        z.extractall(tmp_path / "ssp")
    plant = Slave(PLANT[standard], standard, "plant", tmp_path)
    ctrl = Slave(CONTROLLER[standard], standard, "controller", tmp_path)
    for s, part in [(plant, "plant"), (ctrl, "controller")]:
        names, values = zip(*parameters(tmp_path / "ssp" / "resources" / f"sim-lissajous.{part}.ssv"))
        s.set(names, values)
    plant.fmu.exitInitializationMode()
    ctrl.set(MEASURED, plant.get(MEASURED))
    ctrl.fmu.exitInitializationMode()
    p_out, c_in = Raw(plant, MEASURED, standard), Raw(ctrl, MEASURED, standard)
    c_out, p_in = Raw(ctrl, COMMAND, standard), Raw(plant, COMMAND, standard)
    m, u = p_out.buffer(), c_out.buffer()
    isfinite = math.isfinite
    base, lo, hi = None, [0.0] * 3, [0.0] * 3
    for k in range(steps):
        t = k * h
        p_out.get(m)
        c_in.set(m)
        assert raw_step(ctrl, standard, t, h) == 0, (k, ctrl.lines[-3:])
        c_out.get(u)
        p_in.set(u)
        assert raw_step(plant, standard, t, h) == 0, (k, plant.lines[-3:])
        if k % 1000 == 999:
            assert all(isfinite(x) for x in m) and all(isfinite(x) for x in u), (k, list(m), list(u))
            for i in range(3):
                lo[i], hi[i] = min(lo[i], m[i]), max(hi[i], m[i])
        if k == 10_000:
            base, base_malloc = rss_bytes(), malloc_in_use_bytes()
    grown, kept = rss_bytes() - base, malloc_in_use_bytes() - base_malloc
    print(f"\nFMI {standard}: 10^6 steps, the load within x [{lo[0]:.3f}, {hi[0]:.3f}] m; from step 10^4 "
          f"{kept / 1024:+.0f} KB held, resident {grown / 1024:+.0f} KB")
    assert hi[0] - lo[0] > 1.0  # it flies the figure all along
    assert kept < LIMIT and grown < LIMIT
    for s in (ctrl, plant):
        s.fmu.terminate()
        s.fmu.freeInstance()
