"""Throughput of endure.env.VectorEnv: M worlds of the paper scenario (5 robots, barrier on),
one simulator iteration per step, stepped by random task actions. Robot-steps per second of
wall time (the worlds run on all cores) and of CPU time, best of --repeat rounds.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/env_throughput.py [--envs 256]

Not a test (nothing asserts on time). docs/performance.md has the numbers.
"""

import argparse
import time

import numpy as np

import endure.env


def measure(num_envs, threads, steps):
    env = endure.env.VectorEnv(num_envs, threads=threads, seed=1)
    obs, _ = env.reset()
    rng = np.random.default_rng(0)
    actions = [env.random_actions(rng) * (rng.random((num_envs, env.robots)) < 0.01)
               for _ in range(16)]  # a new task now and then, else carry on
    wall, cpu = time.perf_counter(), time.process_time()
    for k in range(steps):
        env.step(actions[k % len(actions)])
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    robot_steps = num_envs * env.robots * steps
    return robot_steps / wall, robot_steps / cpu, env.threads


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--envs", type=int, default=256)
    parser.add_argument("--steps", type=int, default=400)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    print(f"{'worlds':>6} {'threads':>7} {'robot-steps/s (wall)':>21} {'per CPU-s':>12}")
    for threads in (1, None):
        rounds = [measure(args.envs, threads, args.steps) for _ in range(args.repeat)]
        wall = max(r[0] for r in rounds)
        cpu = max(r[1] for r in rounds)
        print(f"{args.envs:>6} {rounds[0][2]:>7} {wall:>21,.0f} {cpu:>12,.0f}")


if __name__ == "__main__":
    main()
