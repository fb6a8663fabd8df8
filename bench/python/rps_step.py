"""Per-step cost of a 10-robot Robotarium barrier script under endure.rps / endure.rps_v1.

The loop is upstream's barrier example (robots swapping between antipodal points of an
ellipse): get_poses, SI position controller, si_to_uni, unicycle barrier with boundary,
set_velocities, step; no figure, not real time. CPU time per step, best of --repeats runs of
--steps steps after the drive-on phase; the barrier's share is that less the same loop's
without the barrier. With --upstream DIR (a checkout of
robotarium/robotarium_python_simulator, which needs cvxopt) the same loop runs on its `rps`
too, in a child process so that the two packages never share an interpreter, with one BLAS
thread (OPENBLAS_NUM_THREADS=1).

  PYTHONPATH=build/python python3 bench/python/rps_step.py [--version v2|v1] [--robots 10]
"""

import argparse
import contextlib
import io
import json
import os
import random
import subprocess
import sys
import time

import numpy as np


def modules(prefix, version):
    import importlib
    names = ["robotarium", "utilities.barrier_certificates", "utilities.controllers",
             "utilities.transformations"]
    return [importlib.import_module(f"{prefix}.{name}") for name in names]


def loop(prefix, version, n, steps, repeats):
    rob, bc, ctl, tr = modules(prefix, version)
    np.random.seed(1)
    random.seed(1)
    with contextlib.redirect_stdout(io.StringIO()):
        if version == "v2":
            r = rob.Robotarium(number_of_robots=n, show_figure=False, sim_in_real_time=False)
            barrier = bc.create_uni_barrier_certificate_with_boundary()
            control = ctl.create_si_position_controller()
        else:
            r = rob.Robotarium(number_of_robots=n, show_figure=False, sim_in_real_time=False)
            barrier = bc.create_unicycle_barrier_certificate_with_boundary()
            control = ctl.create_si_position_controller()
    si_to_uni = tr.create_si_to_uni_dynamics()
    angles = 2 * np.pi * np.arange(1, 2 * n, 2) / (2 * n)
    ring = np.vstack([np.hstack([np.cos(angles), np.cos(angles + np.pi)]),
                      0.8 * np.hstack([np.sin(angles), np.sin(angles + np.pi)])])
    ids = np.arange(n)
    state = {"flag": 0}

    def run(count, with_barrier=True):
        goal = ring[:, :n] if state["flag"] == 0 else ring[:, n:]
        for _ in range(count):
            x = r.get_poses()
            if np.linalg.norm(goal - x[:2, :], 1) < 0.03:
                state["flag"] = 1 - state["flag"]
                goal = ring[:, :n] if state["flag"] == 0 else ring[:, n:]
            dxu = si_to_uni(control(x[:2, :], goal), x)
            if with_barrier:
                dxu = barrier(dxu, x)
            r.set_velocities(ids, dxu)
            r.step()

    def best_of(with_barrier):
        best = float("inf")
        for _ in range(repeats):
            start = time.process_time()
            run(steps, with_barrier)
            best = min(best, (time.process_time() - start) / steps)
        return best

    run(20)  # warm-up
    step_s = best_of(True)
    # The barrier's share: the same loop without it (the rest costs the same in any state).
    rest_s = best_of(False)
    return {"step_us": step_s * 1e6, "barrier_us": (step_s - rest_s) * 1e6}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--version", choices=("v2", "v1"), default="v2")
    parser.add_argument("--robots", type=int, default=10)
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--upstream", help="a robotarium_python_simulator checkout")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        sys.path.insert(0, args.child)
        print(json.dumps(loop("rps", args.version, args.robots, args.steps, args.repeats)))
        return
    prefix = "endure.rps" if args.version == "v2" else "endure.rps_v1"
    ours = loop(prefix, args.version, args.robots, args.steps, args.repeats)
    print(f"{prefix}: N={args.robots} {ours['step_us']:.1f} us per step "
          f"(of which the barrier {ours['barrier_us']:.1f} us)")
    if args.upstream:
        steps = max(50, args.steps // 20)
        child = subprocess.run(
            [sys.executable, __file__, "--version", args.version, "--robots", str(args.robots),
             "--steps", str(steps), "--repeats", str(min(args.repeats, 3)),
             "--child", os.path.abspath(args.upstream)],
            capture_output=True, text=True, check=True,
            env=dict(os.environ, OPENBLAS_NUM_THREADS="1"))
        theirs = json.loads(child.stdout.strip().splitlines()[-1])
        print(f"upstream rps: N={args.robots} {theirs['step_us']:.1f} us per step "
              f"(of which the barrier {theirs['barrier_us']:.1f} us), "
              f"{theirs['step_us'] / ours['step_us']:.0f} x endure's")


if __name__ == "__main__":
    main()
