"""Benchmarks of the qsls Python module (docs/python.md, "What it costs").

    .venv/bin/python benches/python.py                 # wall-clock medians (noisy machine)
    .venv/bin/python benches/python.py --only update --calls N   # N calls, for callgrind

Under callgrind (with PYTHONHASHSEED=0 OPENBLAS_NUM_THREADS=1, which make it repeat) the
per-call instruction count is the difference between two values of N divided by their
difference (docs/python.md gives the recipe), the figure of record.
"""
import argparse
import itertools
import statistics
import time

import numpy as np

import qsls
from qsls.gym import SlungLoadVectorEnv


def median_time(f, number, repeat=7):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            f()
        times.append((time.perf_counter() - t0) / number)
    return statistics.median(times)


def setups():
    law = qsls.Controller.from_scenario("sim-lissajous")
    plant = qsls.Plant.from_scenario("sim-lissajous")
    m = plant.measurement
    command = law.update(0.0, m)
    clock = itertools.count(0.0, 1e-3)  # the law wants times that do not decrease
    native = law._c
    return {
        "update": lambda: law.update(next(clock), m),
        "update-native": lambda: native.update(next(clock), m),
        "plant-step": lambda: plant.step(command),
    }


def controller_fmu_step(fmu="target/fmu/QslsUdeController.fmu"):
    """One 1 ms step of the controller FMU through fmpy: set the 16 measurement inputs,
    doStep, get the 4 command outputs (the comparison the Python module is measured against)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    names = [f"{b}[{i}]" for b in ("load.position", "load.velocity", "quad.position",
                                   "quad.velocity") for i in (1, 2, 3)]
    names += [f"quad.attitude[{i}]" for i in (1, 2, 3, 4)]
    inputs = [vr[n] for n in names]
    outputs = [vr["command.thrust"]] + [vr[f"command.body_rates[{i}]"] for i in (1, 2, 3)]
    f = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier="QslsUdeController",
                  instanceName="bench")
    f.instantiate()
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.exitInitializationMode()
    state = [0.5, 0, -1, 0, 0, 0, 0.5, 0, -1.6, 0, 0, 0, 1, 0, 0, 0]
    clock = itertools.count(0.0, 1e-3)

    def step():
        f.setReal(inputs, state)
        f.doStep(currentCommunicationPoint=next(clock), communicationStepSize=1e-3)
        return f.getReal(outputs)

    return step


def vector_throughput(mode, num_envs=256, steps=400):
    env = SlungLoadVectorEnv(num_envs, mode=mode, plant="analytic", scenario="sim-lissajous",
                             control_period=0.01)
    env.reset(seed=0)
    actions = np.zeros((num_envs, 4))
    rates = []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(steps):
            env.step(actions)
        rates.append(num_envs * steps / (time.perf_counter() - t0))
    return statistics.median(rates)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", choices=["update", "update-native", "plant-step", "vector-ctbr",
                                       "vector-residual"])
    ap.add_argument("--calls", type=int, default=0)
    args = ap.parse_args()
    if args.only and args.calls:
        if args.only.startswith("vector"):
            env = SlungLoadVectorEnv(256, mode=args.only.split("-")[1], plant="analytic",
                                     control_period=0.01)
            env.reset(seed=0)
            a = np.zeros((256, 4))
            for _ in range(args.calls):
                env.step(a)
        else:
            f = setups()[args.only]
            for _ in range(args.calls):
                f()
        return
    for name, f in setups().items():
        print(f"{name:16s} {median_time(f, 20000) * 1e6:8.3f} us per call")
    try:
        f = controller_fmu_step()
        print(f"{'controller FMU':16s} {median_time(f, 5000) * 1e6:8.3f} us per 1 ms step through fmpy")
    except FileNotFoundError:
        print("controller FMU: target/fmu/QslsUdeController.fmu is missing (make fmu)")
    t = median_time(lambda: qsls.run("sim-lissajous"), 1, repeat=5)
    print(f"{'run sim-lissajous':16s} {t * 1e3:8.1f} ms (60 s at 1 kHz, time series to numpy)")
    for mode in ("ctbr", "residual"):
        print(f"{'vector ' + mode:16s} {vector_throughput(mode):10.0f} env steps/s "
              "(256 envs, 10 ms steps of 10 plant steps, analytic plant)")


if __name__ == "__main__":
    main()
