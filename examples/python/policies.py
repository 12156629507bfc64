"""Two baseline policies in the vector environment: random actions and a zero residual (which
flies the UDE law itself), with the mean episode return of each.

    .venv/bin/python examples/python/policies.py [--num-envs 64] [--duration 10]

A learnt residual policy has to beat the zero residual's return.
"""
import argparse

import numpy as np

from qsls.gym import SlungLoadVectorEnv


def mean_return(env, policy, seed):
    """Fly one episode in every environment (they all last the same number of steps)."""
    obs, _ = env.reset(seed=seed)
    total = np.zeros(env.num_envs)
    alive = np.ones(env.num_envs, dtype=bool)
    while alive.any():
        obs, reward, terminated, truncated, _ = env.step(policy(obs))
        total += np.where(alive, reward, 0.0)
        alive &= ~(terminated | truncated)
    return total.mean()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--num-envs", type=int, default=64)
    ap.add_argument("--duration", type=float, default=10.0, help="episode length [s]")
    ap.add_argument("--plant", default="analytic")
    args = ap.parse_args()

    env = SlungLoadVectorEnv(args.num_envs, mode="residual", plant=args.plant, initial_spread=0.1,
                             set={"duration_s": args.duration, "window_s": [0.0, args.duration]})
    rng = np.random.default_rng(0)
    policies = {
        "zero residual (the UDE law)": lambda obs: np.zeros((args.num_envs, 4)),
        "random residual": lambda obs: rng.uniform(-1, 1, size=(args.num_envs, 4)),
    }
    steps = round(args.duration / env.control_period)
    print(f"{args.num_envs} environments, {steps} steps of {env.control_period * 1e3:.0f} ms, "
          f"reward -||p_L - p_d|| [m] - 0.01 ||a||^2 per step")
    for name, policy in policies.items():
        print(f"  {name:28s} mean return {mean_return(env, policy, seed=1):9.3f}")


if __name__ == "__main__":
    main()
