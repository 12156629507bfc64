"""The UDE law inside a loop you write around a qsls plant, with a wind gust of your own.

    .venv/bin/python examples/python/own_loop.py [--plant rigid] [--duration 20]

`qsls.Controller` is the law (any of `qsls.laws()`), `qsls.Plant` the plant (any of
`qsls.plants()`); the loop holds each command over the control period (10 plant steps of 1 ms)
and pushes the load with a gust from half-time that the UDE has to estimate. Without the gust this loop is
`qsls run`'s, to the last bit (tests/python/test_python_module.py).
"""
import argparse

import numpy as np

import qsls


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="exp-lissajous-0.5")
    ap.add_argument("--plant", default="rigid")
    ap.add_argument("--law", default="ude")
    ap.add_argument("--duration", type=float, default=20.0)
    args = ap.parse_args()

    sets = {"sensing.motion_capture": False}  # the law sees the true state here
    s = qsls.scenario(args.scenario, set=sets)
    plant = qsls.Plant.from_scenario(s, plant=args.plant)
    law = qsls.Controller.from_scenario(s, plant=args.plant, controller=args.law)
    period, dt = s["control_period_s"], plant.timestep
    substeps = round(period / dt)

    errors, estimates = [], []
    for i in range(round(args.duration / period)):
        t = i * period
        command = law.update(t, plant.measurement)
        d = law.diagnostics
        errors.append(np.linalg.norm(d["e_p"]))
        estimates.append(d.get("delta_l_hat", [0, 0, 0])[0])
        # a gust on the load from half-time: 20 mN along x (the paper's frame: x forward)
        gust = np.array([0.02, 0.0, 0.0]) if t >= args.duration / 2 else None
        for _ in range(substeps):
            plant.step(command, load_force=gust)

    errors = np.array(errors)
    half, second = len(errors) // 2, round(1.0 / period)
    print(f"{args.law} on {plant.kind}: mean load error {100 * errors[half - second:half].mean():.2f} cm "
          f"in the second before the gust, {100 * errors[-second:].mean():.2f} cm in the last second")
    print(f"the law's load-disturbance estimate along x at the end: {estimates[-1]:.3f} m/s^2 "
          f"(the gust is 0.02 N on a {s['plant']['model']['m_l']} kg load)")


if __name__ == "__main__":
    main()
