"""Fly a scenario from Python and plot the load against its reference.

    .venv/bin/python examples/python/fly_and_plot.py [--scenario sim-lissajous] [--plant mujoco]
                                                      [--out flight.png] [--duration 60]

The run is `qsls run`'s, to the last bit (tests/python/test_python_module.py checks it).
"""
import argparse

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402

import qsls  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="sim-lissajous")
    ap.add_argument("--plant", default=None, help="analytic, rigid or mujoco (default: the scenario's)")
    ap.add_argument("--duration", type=float, default=None, help="seconds (default: the scenario's)")
    ap.add_argument("--out", default="flight.png")
    args = ap.parse_args()

    sets = {}
    if args.duration is not None:
        sets = {"duration_s": args.duration, "window_s": [0.0, args.duration]}
    run = qsls.run(args.scenario, plant=args.plant, set=sets)
    s, ts = run.summary, run.timeseries
    print(f"{s['scenario']} on {s['plant']} with {s['controller']}: mean load error "
          f"{100 * s['mean_load_error_m']:.2f} cm over {s['window_s']} s")

    fig, (top, bottom) = plt.subplots(1, 2, figsize=(11, 4.5))
    # the paper's frame has e3 down: plot -z up
    top.plot(ts["p_d_x_m"], ts["p_d_y_m"], "k--", lw=1, label="reference $p_d$")
    top.plot(ts["p_load_x_m"], ts["p_load_y_m"], lw=1, label="load $p_L$")
    top.plot(ts["p_quad_x_m"], ts["p_quad_y_m"], lw=0.8, alpha=0.6, label="quadrotor $p_Q$")
    top.set(xlabel="x [m]", ylabel="y [m]", title="path seen from above", aspect="equal")
    top.legend(loc="upper right", fontsize=8)
    bottom.plot(ts["t_s"], 100 * ts["load_error_m"])
    bottom.set(xlabel="t [s]", ylabel="load error [cm]", title="$\\|p_L - p_d\\|$", yscale="log")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
