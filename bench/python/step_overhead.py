"""What calling endure from Python costs (CPU time, not wall time, as the machine is shared):

1. Simulation.step() called once per iteration from a Python loop, against one step(n) call
   that runs the n iterations inside C++, at N = 5 robots; and reading the poses view.
2. endure.run() against the `endure run --json` process, for the default scenario.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/step_overhead.py [--cli build/bin/endure]

Best of --repeat rounds; not a test (nothing asserts on time).
"""

import argparse
import pathlib
import resource
import subprocess
import time

import endure


def cpu_s(fn):
    start = time.process_time()
    fn()
    return time.process_time() - start


def best(fn, repeat):
    return min(cpu_s(fn) for _ in range(repeat))


def child_cpu_s():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def main():
    root = pathlib.Path(__file__).resolve().parents[2]
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cli", default=str(root / "build" / "bin" / "endure"))
    parser.add_argument("--iterations", type=int, default=20000)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    n = args.iterations

    # Each measurement steps a fresh simulation from the same start, so the work is the same.
    def inside_cpp():
        endure.Simulation(policy="energy-aware").step(n)

    def python_loop():
        sim = endure.Simulation(policy="energy-aware")
        step = sim.step
        for _ in range(n):
            step()

    def python_loop_reading_poses():
        sim = endure.Simulation(policy="energy-aware")
        step = sim.step
        for _ in range(n):
            step()
            sim.poses

    def construct_only():
        endure.Simulation(policy="energy-aware")

    setup_s = best(construct_only, args.repeat)
    cpp_s = best(inside_cpp, args.repeat) - setup_s
    loop_s = best(python_loop, args.repeat) - setup_s
    poses_s = best(python_loop_reading_poses, args.repeat) - setup_s
    us = 1e6 / n
    print(f"N = 5 robots, {n} iterations, best of {args.repeat} (CPU time)")
    print(f"  C++ step (one step({n}) call):        {cpp_s * us:8.2f} us per iteration")
    print(f"  step() from a Python loop:            {loop_s * us:8.2f} us per iteration "
          f"(+{(loop_s - cpp_s) * us:.2f} us)")
    print(f"  step() + reading sim.poses:           {poses_s * us:8.2f} us per iteration "
          f"(+{(poses_s - cpp_s) * us:.2f} us)")

    # The binding's own cost, without any simulation work: a call that steps nothing, and
    # making the poses view.
    calls = 200000
    idle = endure.Simulation(policy="energy-aware")

    def empty_calls():
        step = idle.step
        for _ in range(calls):
            step(0)

    def poses_reads():
        for _ in range(calls):
            idle.poses

    def python_loop_only():
        for _ in range(calls):
            pass

    loop_overhead_s = best(python_loop_only, args.repeat)
    print(f"  step(0) call alone:                   "
          f"{(best(empty_calls, args.repeat) - loop_overhead_s) / calls * 1e6:8.2f} us")
    print(f"  sim.poses view alone:                 "
          f"{(best(poses_reads, args.repeat) - loop_overhead_s) / calls * 1e6:8.2f} us")

    def python_run():
        endure.run()

    def cli_run():
        subprocess.run([args.cli, "run", "--json"], check=True, capture_output=True)

    py_run_s = best(python_run, args.repeat)
    cli_times = []
    for _ in range(args.repeat):
        before = child_cpu_s()
        cli_run()
        cli_times.append(child_cpu_s() - before)
    print("default scenario (paper, 10000 iterations, energy-aware, seed 1)")
    print(f"  endure.run():                          {py_run_s * 1e3:8.1f} ms")
    print(f"  endure run --json (process):           {min(cli_times) * 1e3:8.1f} ms")


if __name__ == "__main__":
    main()
