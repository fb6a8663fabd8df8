"""Random agents in endure's learning environment: 64 worlds stepped together in C++ (the
vector form a learner trains on), each robot picking a random task whenever it is idle and
charging when low. Prints the throughput and plots the mean episode return.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/learning_env.py OUT_DIR
"""

import pathlib
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import endure.env  # noqa: E402


def random_agents(obs, env, rng):
    """Action 0 (carry on) unless idle; idle robots fetch a random site, low ones charge."""
    idle = (obs[..., 6] == 0) & (obs[..., 7] == 0)
    low = obs[..., 4] < 0.4
    fetch = rng.integers(1, 1 + env.sites, size=idle.shape)
    charge = rng.integers(1 + env.sites, 1 + env.sites + env.stations, size=idle.shape)
    return np.where(idle, np.where(low, charge, fetch), 0).astype(np.int32)


def main(out_dir):
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    env = endure.env.VectorEnv(num_envs=64, iterations_per_step=10, max_steps=300, seed=1)
    rng = np.random.default_rng(0)
    obs, _ = env.reset()
    returns = np.zeros(env.num_envs)
    finished = []
    steps = 600
    start = time.perf_counter()
    for _ in range(steps):
        obs, reward, dead, truncated, infos = env.step(random_agents(obs, env, rng))
        returns += reward.sum(axis=1)
        for m in np.flatnonzero(infos["done"]):
            finished.append(returns[m])
            returns[m] = 0.0
    seconds = time.perf_counter() - start
    robot_steps = env.num_envs * env.robots * steps * 10
    print(f"{len(finished)} episodes of 100 s, mean return {np.mean(finished):.1f} "
          f"(value delivered minus 10 per death); {robot_steps / seconds:,.0f} robot-iterations/s "
          f"on {env.threads} threads")

    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.hist(finished, bins=20, color="tab:blue")
    ax.set_xlabel("episode return (value)")
    ax.set_ylabel("episodes (count)")
    ax.set_title("Random agents, 64 worlds of the paper scenario", fontsize="small")
    fig.tight_layout()
    fig.savefig(out_dir / "random_agents_returns.png", dpi=120)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/learning_env")
