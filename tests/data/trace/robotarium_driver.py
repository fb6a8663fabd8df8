#!/usr/bin/env python3
"""Runs an `endure trace` input on the REAL Robotarium Python simulator (the `rps` package).

  python3 robotarium_driver.py INPUT.json > robotarium.csv
  endure trace INPUT.json > endure.csv
  python3 robotarium_driver.py --compare robotarium.csv endure.csv

Works with the classic v1 API (commit 5ec16db) and upstream V2 (b23069e); pick the rps checkout
that matches the input's "profile". Needs numpy, matplotlib (imported by rps) and, for a barrier,
cvxopt. See docs/robotarium-conformance.md.
"""
import json
import os
import sys

# numpy's AVX-512 sin/cos/arctan2 differ from glibc by a few ULP; endure uses glibc.
os.environ.setdefault(
    "NPY_DISABLE_CPU_FEATURES",
    "AVX512F AVX512CD AVX512_SKX AVX512_CLX AVX512_CNL AVX512_ICL")

import numpy as np  # noqa: E402


def run(spec):
    import contextlib
    import rps.robotarium as robotarium
    import rps.utilities.controllers as ctl
    import rps.utilities.barrier_certificates as bc
    from rps.utilities.transformations import create_si_to_uni_dynamics

    v2 = hasattr(ctl, "create_uni_position_controller")
    if (spec["profile"] == "v2") != v2:
        raise SystemExit("the installed rps is %s but the input asks for %s"
                         % ("V2" if v2 else "v1", spec["profile"]))
    x0 = np.array(spec["initial_poses"], dtype=float).T.copy()
    goals = np.array(spec["goals"], dtype=float).T.copy()
    n = x0.shape[1]
    kwargs = dict(number_of_robots=n, show_figure=False, sim_in_real_time=False,
                  initial_conditions=x0)
    if v2:
        kwargs["skip_initialization"] = True  # start exactly at the initial poses (§9)
    # rps prints banners and debug output; keep stdout for the CSV.
    with contextlib.redirect_stdout(sys.stderr):
        r = robotarium.Robotarium(**kwargs)
    si_ctl = ctl.create_si_position_controller()
    si_to_uni = create_si_to_uni_dynamics()
    uni_ctl = ctl.create_uni_position_controller() if v2 else \
        ctl.create_clf_unicycle_position_controller()
    barrier = None
    if spec.get("barrier", "none") == "unicycle_with_boundary":
        barrier = bc.create_uni_barrier_certificate_with_boundary() if v2 else \
            bc.create_unicycle_barrier_certificate_with_boundary()

    rows = ["iteration,robot,x,y,theta"]
    x = r.get_poses()
    for k in range(1, spec["iterations"] + 1):
        if spec["controller"] == "si_position":
            dxu = si_to_uni(si_ctl(x[:2, :], goals), x)
        else:
            dxu = uni_ctl(x, goals)
        if barrier is not None:
            dxu = barrier(dxu, x)
        r.set_velocities(np.arange(n), dxu)
        with contextlib.redirect_stdout(sys.stderr):
            r.step()
        x = r.get_poses()
        p = np.array(x, copy=True)  # v1 returns the live pose array
        for i in range(n):
            rows.append("%d,%d,%.17g,%.17g,%.17g" % (k, i, p[0, i], p[1, i], p[2, i]))
    return "\n".join(rows) + "\n"


def compare(a_path, b_path):
    a = np.loadtxt(a_path, delimiter=",", skiprows=1, ndmin=2)
    b = np.loadtxt(b_path, delimiter=",", skiprows=1, ndmin=2)
    if a.shape != b.shape or not np.array_equal(a[:, :2], b[:, :2]):
        print("different shapes or row order: %s vs %s" % (a.shape, b.shape))
        return 1
    same_bits = sum(1 for la, lb in zip(open(a_path), open(b_path)) if la == lb) - 1
    pos = np.hypot(a[:, 2] - b[:, 2], a[:, 3] - b[:, 3])
    head = np.abs(np.arctan2(np.sin(a[:, 4] - b[:, 4]), np.cos(a[:, 4] - b[:, 4])))
    print("rows: %d, bit-identical rows: %d" % (len(a), same_bits))
    print("max position gap: %.3g m, max heading gap: %.3g rad" % (pos.max(), head.max()))
    for k in (10, 100, 300, 600, 1000):
        sel = a[:, 0] <= k
        if sel.any() and k <= a[:, 0].max():
            print("  up to iteration %4d: max position gap %.3g m" % (k, pos[sel].max()))
    return 0 if same_bits == len(a) else 1


def main(argv):
    if len(argv) == 3 and argv[0] == "--compare":
        return compare(argv[1], argv[2])
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[0]) as f:
        sys.stdout.write(run(json.load(f)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
