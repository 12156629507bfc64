"""The cost of one 1 ms communication step of QslsPlant.fmu, per plant kind, through fmpy
(FMU2Slave: set the 4 command inputs, doStep, get the 16 measurement outputs) and through
libcosim (the plant alone in an execution, one step). Wall time per step, median of 5 runs of
2000 steps, on this machine. libcosim 0.0.6 ignores FMI 2.0 Enumeration variables, so it cannot
set `plant.kind`: through libcosim only the default kind (analytic) is measured. Usage: .venv/bin/python scripts/plant_fmu_cost.py [target/fmu/QslsPlant.fmu]"""
import sys
import time

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

PLANT = sys.argv[1] if len(sys.argv) > 1 else "target/fmu/QslsPlant.fmu"
STEPS, RUNS = 2000, 5
md = read_model_description(PLANT)
vr = {v.name: v.valueReference for v in md.modelVariables}
kinds = {i.name: int(i.value) for i in next(v for v in md.modelVariables if v.name == "plant.kind").declaredType.items}
inputs = [vr["command.thrust"]] + [vr[f"command.body_rates[{i}]"] for i in (1, 2, 3)]
outputs = [vr[f"{b}[{i}]"] for b in ("load.position", "load.velocity", "quad.position", "quad.velocity") for i in (1, 2, 3)]
outputs += [vr[f"quad.attitude[{i}]"] for i in (1, 2, 3, 4)]
hover = [(0.21 + 0.05) * 9.81, 0.0, 0.0, 0.0]
unzipped = extract(PLANT)


def fmpy_cost(kind):
    times = []
    for _ in range(RUNS):
        f = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="QslsPlant", instanceName="p")
        f.instantiate(); f.setupExperiment(startTime=0.0); f.enterInitializationMode()
        f.setInteger([vr["plant.kind"], vr["disturbance.brownian"]], [kinds[kind], 1])
        f.exitInitializationMode()
        t, start = 0.0, time.perf_counter()
        for _ in range(STEPS):
            f.setReal(inputs, hover)
            f.doStep(currentCommunicationPoint=t, communicationStepSize=1e-3)
            f.getReal(outputs)
            t += 1e-3
        times.append((time.perf_counter() - start) / STEPS)
        f.terminate(); f.freeInstance()
    return float(np.median(times))


def libcosim_cost(kind):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimSlave import CosimLocalSlave
    log_output_level(CosimLogLevel.ERROR)
    times = []
    for _ in range(RUNS):
        ex = CosimExecution.from_step_size(step_size=1_000_000)
        slave = ex.add_local_slave(CosimLocalSlave(fmu_path=PLANT, instance_name="p"))
        assert kind == "analytic", "libcosim cannot set plant.kind (an Enumeration)"
        for r, v in zip(inputs, hover):
            ex.real_initial_value(slave, r, v)
        start = time.perf_counter()
        ex.step(STEPS)
        times.append((time.perf_counter() - start) / STEPS)
    return float(np.median(times))


for kind in ("analytic", "rigid", "mujoco"):
    a = fmpy_cost(kind)
    b = f"{libcosim_cost(kind) * 1e6:8.2f} us/step" if kind == "analytic" else "n/a (cannot set plant.kind)"
    print(f"{kind:9s} fmpy {a * 1e6:8.2f} us/step   libcosim {b}")
