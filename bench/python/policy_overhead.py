"""What a whole-world policy written in Python costs per iteration (CPU time, best of
--repeat): a trivial one (returns None: every robot carries on) at N = 5, and a numpy-vectorised
one (idle robots fetch site i % S, low ones charge) at N = 1000, each beside the C++ greedy
baseline on the same scenario. The difference bounds the Python layer's overhead (greedy does
more work than either Python policy).

    PYTHONPATH=build/python /usr/bin/python3 bench/python/policy_overhead.py

Not a test (nothing asserts on time). docs/python.md has the numbers.
"""

import argparse
import time

import numpy as np

import endure


class Trivial(endure.Policy):
    name = "bench-trivial"

    def decide(self, world):
        return None


class Vectorised(endure.Policy):
    name = "bench-vectorised"

    def decide(self, world):
        n = len(world.alive)
        commands = endure.Commands(n)
        idle = world.alive & (world.task == 0) & (world.carrying < 0)
        low = world.alive & (world.energy_pct < 40) & (world.task != 2) & (world.carrying < 0)
        sites = len(world.model["treasures_m"])
        stations = len(world.model["stations_m"])
        index = np.arange(n)
        commands.kind[idle] = endure.Commands.FETCH
        commands.target[idle] = index[idle] % sites
        commands.kind[low] = endure.Commands.CHARGE
        commands.target[low] = index[low] % stations
        commands.charge_to_pct[low] = 100.0
        return commands


def us_per_iteration(policy, overrides, iterations, repeat):
    best = float("inf")
    for _ in range(repeat):
        sim = endure.Simulation(policy=policy, seed=1, overrides=overrides)
        start = time.process_time()
        sim.step(iterations)
        best = min(best, time.process_time() - start)
    return best / iterations * 1e6


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    large = {"robots.count": 1000, "arena.x_min_m": -20.0, "arena.x_max_m": 20.0,
             "arena.y_min_m": -20.0, "arena.y_max_m": 20.0}
    cases = [("trivial", Trivial, {}, 5, 5000), ("vectorised", Vectorised, large, 1000, 100)]
    print(f"{'policy':>12} {'robots':>6} {'Python us/it':>13} {'greedy us/it':>13} {'difference':>11}")
    for label, policy, overrides, robots, iterations in cases:
        py_us = us_per_iteration(policy, overrides, iterations, args.repeat)
        greedy_us = us_per_iteration("greedy", overrides, iterations, args.repeat)
        print(f"{label:>12} {robots:>6} {py_us:>13.1f} {greedy_us:>13.1f} "
              f"{py_us - greedy_us:>11.1f}")


if __name__ == "__main__":
    main()
