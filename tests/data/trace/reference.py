#!/usr/bin/env python3
"""Independent numpy re-implementation of the Robotarium kinematics used by `endure trace`.

It follows the Python simulator's own vectorised code shape and floating-point operation order
(docs/robotarium-conformance.md, /work/shared/docs/robotarium-model.md sections 2, 3, 6, 7), for
profiles "v1" (classic API, commit 5ec16db) and "v2" (upstream V2, commit b23069e), barrier
"none" only (the QP cannot be matched bitwise).

Usage:
  reference.py INPUT.json            # CSV to stdout
  reference.py --regenerate          # rewrite every tests/data/trace/*.csv from its .json

numpy's AVX-512 (SVML) sin/cos/arctan2 differ from glibc by a few ULP, so this script disables
them before importing numpy (robotarium-model.md section 11). Needs Debian's python3-numpy.
"""
import json
import os
import sys

os.environ.setdefault(
    "NPY_DISABLE_CPU_FEATURES",
    "AVX512F AVX512CD AVX512_SKX AVX512_CLX AVX512_CNL AVX512_ICL")

import numpy as np  # noqa: E402  (must come after the environment variable)

PROFILES = {
    # dt, wheel radius, base length, max wheel speed, SI gains, SI limit, uni projection
    "v1": dict(dt=0.033, r=0.016, l=0.105, max_lin=0.2, gain=1.0, limit=0.15, d=None),
    "v2": dict(dt=0.033, r=0.016, l=0.11, max_lin=0.2, gain=0.8, limit=0.15, d=0.03),
}


def uni_to_diff(p, dxu):
    r, l = p["r"], p["l"]
    return np.vstack((1/(2*r)*(2*dxu[0, :]-l*dxu[1, :]), 1/(2*r)*(2*dxu[0, :]+l*dxu[1, :])))


def diff_to_uni(p, dxdd):
    r, l = p["r"], p["l"]
    return np.vstack((r/(2)*(dxdd[0, :]+dxdd[1, :]), r/l*(dxdd[1, :]-dxdd[0, :])))


def threshold(p, dxu):
    max_wheel = p["max_lin"]/p["r"]
    dxdd = uni_to_diff(p, dxu)
    to_thresh = np.absolute(dxdd) > max_wheel
    dxdd[to_thresh] = max_wheel*np.sign(dxdd[to_thresh])
    return diff_to_uni(p, dxdd)


def step(p, version, poses, dxu):
    dt = p["dt"]
    v = threshold(p, dxu)
    if version == "v1":
        poses[0, :] = poses[0, :] + dt*np.cos(poses[2, :])*v[0, :]
        poses[1, :] = poses[1, :] + dt*np.sin(poses[2, :])*v[0, :]
    else:
        t = dt*v[0, :]
        poses[0, :] = poses[0, :] + t*np.cos(poses[2, :])
        poses[1, :] = poses[1, :] + t*np.sin(poses[2, :])
    poses[2, :] = poses[2, :] + dt*v[1, :]
    poses[2, :] = np.arctan2(np.sin(poses[2, :]), np.cos(poses[2, :]))


def si_position_controller(p, version, xi, goals):
    k, limit = p["gain"], p["limit"]
    n = xi.shape[1]
    dxi = np.zeros((2, n))
    # V2 writes diag(k, k) @ (goals - xi); each entry is k*e + 0*e', which rounds to k*e.
    dxi[0][:] = k*(goals[0][:]-xi[0][:])
    dxi[1][:] = k*(goals[1][:]-xi[1][:])
    norms = np.linalg.norm(dxi, axis=0)
    idxs = norms > limit
    if np.any(idxs):
        if version == "v1":
            dxi[:, idxs] *= limit/norms[idxs]
        else:
            dxi[:, idxs] = limit*dxi[:, idxs]/norms[idxs]
    return dxi


def si_to_uni_dynamics(version, dxi, poses, gain=1, w_lim=np.pi):
    n = dxi.shape[1]
    dxu = np.zeros((2, n))
    if version == "v1":
        a = np.cos(poses[2, :])
        b = np.sin(poses[2, :])
        dxu[0, :] = gain*(a*dxi[0, :] + b*dxi[1, :])
        dxu[1, :] = w_lim*np.arctan2(-b*dxi[0, :] + a*dxi[1, :], dxu[0, :])/(np.pi/2)
        return dxu
    for i in range(n):
        h = poses[2, i]
        c, s = np.cos(h), np.sin(h)
        # V2 uses np.dot of 2-vectors; written out as the plain sum it computes.
        f = c*dxi[0, i] + s*dxi[1, i]
        q = -s*dxi[0, i] + c*dxi[1, i]
        dxu[0, i] = gain*f
        dxu[1, i] = w_lim*np.arctan2(q, f)/(np.pi/2)
    return dxu


def clf_unicycle_position_controller(states, positions, kv=0.8, kw=3):
    dxu = np.zeros((2, states.shape[1]))
    pos_error = positions - states[:2][:]
    rot_error = np.arctan2(pos_error[1][:], pos_error[0][:])
    dist = np.linalg.norm(pos_error, axis=0)
    dxu[0][:] = kv*dist*np.cos(rot_error-states[2][:])
    dxu[1][:] = kw*dist*np.sin(rot_error-states[2][:])
    return dxu


def uni_position_controller_v2(p, states, goals):
    d = p["d"]
    xi = states[0:2, :] + d*np.array([np.cos(states[2, :]), np.sin(states[2, :])])
    dxi = si_position_controller(p, "v2", xi, goals)
    n = states.shape[1]
    dxu = np.zeros((2, n))
    for i in range(n):
        h = states[2, i]
        c, s = np.cos(h), np.sin(h)
        # (T @ R) @ dxi with T = diag(1, 1/d), written out.
        dxu[0, i] = c*dxi[0, i] + s*dxi[1, i]
        dxu[1, i] = ((1/d)*(-s))*dxi[0, i] + ((1/d)*c)*dxi[1, i]
    return dxu


def run(spec):
    version = spec["profile"]
    p = PROFILES[version]
    if spec.get("barrier", "none") != "none":
        raise SystemExit("reference.py: only barrier \"none\" can be matched bitwise")
    poses = np.array(spec["initial_poses"], dtype=float).T.copy()
    goals = np.array(spec["goals"], dtype=float).T.copy()
    out = ["iteration,robot,x,y,theta"]
    for k in range(1, spec["iterations"] + 1):
        x = poses.copy()
        if spec["controller"] == "si_position":
            dxi = si_position_controller(p, version, x[:2, :], goals)
            dxu = si_to_uni_dynamics(version, dxi, x)
        elif version == "v1":
            dxu = clf_unicycle_position_controller(x, goals)
        else:
            dxu = uni_position_controller_v2(p, x, goals)
        step(p, version, poses, dxu)
        for i in range(poses.shape[1]):
            out.append("%d,%d,%.17g,%.17g,%.17g" % (k, i, poses[0, i], poses[1, i], poses[2, i]))
    return "\n".join(out) + "\n"


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    if argv == ["--regenerate"]:
        for name in sorted(os.listdir(here)):
            if name.endswith(".json"):
                with open(os.path.join(here, name)) as f:
                    csv = run(json.load(f))
                with open(os.path.join(here, name[:-5] + ".csv"), "w") as f:
                    f.write(csv)
                print("wrote", name[:-5] + ".csv", file=sys.stderr)
        return 0
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[0]) as f:
        sys.stdout.write(run(json.load(f)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
