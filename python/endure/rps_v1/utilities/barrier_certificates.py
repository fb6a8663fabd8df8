"""Barrier certificates (classic rps.utilities.barrier_certificates) at the exact QP optimum.

The classic certificates have no octagon rows: SI velocities faster than magnitude_limit are
scaled down to it first, in the caller's dxi as upstream does, then min |u - u_hat|^2 is solved
over the pair rows (and the boundary rows) by endure's Goldfarb-Idnani solver (C++). As
upstream, the solver's answer is returned whatever its status. The differential-drive ("robust")
certificates solve their wheel-speed QP with the same solver.
"""

import numpy as np

from endure._endure import rps as _kernels
from endure.rps_v1.utilities.transformations import *  # noqa: F401,F403 (upstream re-exports)
from endure.rps_v1.utilities.transformations import create_si_to_uni_mapping, \
    create_uni_to_si_dynamics


def _check_gains(function, barrier_gain, safety_radius, magnitude_limit, unsafe_gain=None):
    values = [("the barrier gain (barrier_gain)", barrier_gain),
              ("the safe distance between robots (safety_radius)", safety_radius),
              ("the maximum linear velocity of the robot (magnitude_limit)", magnitude_limit)]
    if unsafe_gain is not None:
        values.append(("the barrier gain outside the safe set (unsafe_barrier_gain)",
                       unsafe_gain))
    for what, value in values:
        assert isinstance(value, (int, float)), (f"In the function {function}, {what} must be an "
                                                 f"integer or float. Received type "
                                                 f"{type(value).__name__}.")
    assert barrier_gain > 0, (f"In the function {function}, the barrier gain (barrier_gain) "
                              f"must be positive. Received {barrier_gain!r}.")
    if unsafe_gain is not None:
        assert unsafe_gain > 0, (f"In the function {function}, the barrier gain outside the safe "
                                 f"set (unsafe_barrier_gain) must be positive. Received "
                                 f"{unsafe_gain!r}.")
    assert safety_radius >= 0.12, (f"In the function {function}, the safe distance between "
                                   f"robots (safety_radius) must be at least the robot's "
                                   f"diameter (0.12 m). Received {safety_radius!r}.")
    assert magnitude_limit > 0, (f"In the function {function}, the maximum linear velocity "
                                 f"(magnitude_limit) must be positive. Received "
                                 f"{magnitude_limit!r}.")
    assert magnitude_limit <= 0.2, (f"In the function {function}, the maximum linear velocity "
                                    f"(magnitude_limit) must be at most the robot's 0.2 m/s. "
                                    f"Received {magnitude_limit!r}.")


def _check_inputs(function, u, x, x_rows, u_name, x_name):
    for value, name in ((u, u_name), (x, x_name)):
        assert isinstance(value, np.ndarray), (f"In the function created by {function}, {name} "
                                               f"must be a numpy array. Received type "
                                               f"{type(value).__name__}.")
    assert x.shape[0] == x_rows, (f"In the function created by {function}, {x_name} must have "
                                  f"{x_rows} rows. Received dimension {x.shape[0]}.")
    assert u.shape[0] == 2, (f"In the function created by {function}, {u_name} must have 2 "
                             f"rows. Received dimension {u.shape[0]}.")
    assert x.shape[1] == u.shape[1], (
        f"In the function created by {function}, {x_name} and {u_name} must have one column per "
        f"robot. Received {x.shape[0]} x {x.shape[1]} and {u.shape[0]} x {u.shape[1]} arrays.")


def _si(function, barrier_gain, safety_radius, magnitude_limit, boundary_points=None,
        unsafe_gain=0.0):
    box = None if boundary_points is None else np.asarray(boundary_points, dtype=float)

    def f(dxi, x):
        _check_inputs(function, dxi, x, 2, "the single-integrator velocities (dxi)",
                      "the robot states (x)")
        u, _ = _kernels.si_barrier(dxi, x, safety_radius, barrier_gain, None, box,
                                   magnitude_limit, True, unsafe_gain)
        return u

    return f


def create_single_integrator_barrier_certificate(barrier_gain=100, safety_radius=0.17,
                                                 magnitude_limit=0.2):
    """f(dxi 2xN, x 2xN) -> safe dxi keeping the robots safety_radius apart."""
    name = "create_single_integrator_barrier_certificate"
    _check_gains(name, barrier_gain, safety_radius, magnitude_limit)
    return _si(name, barrier_gain, safety_radius, magnitude_limit)


def create_single_integrator_barrier_certificate_with_boundary(
        barrier_gain=100, safety_radius=0.17, magnitude_limit=0.2,
        boundary_points=np.array([-1.6, 1.6, -1.0, 1.0])):
    """As create_single_integrator_barrier_certificate, plus rows keeping each robot
    safety_radius/2 inside boundary_points [x_min, x_max, y_min, y_max]."""
    name = "create_single_integrator_barrier_certificate_with_boundary"
    _check_gains(name, barrier_gain, safety_radius, magnitude_limit)
    return _si(name, barrier_gain, safety_radius, magnitude_limit, boundary_points)


def create_single_integrator_barrier_certificate2(barrier_gain=100, unsafe_barrier_gain=1e6,
                                                  safety_radius=0.17, magnitude_limit=0.2):
    """As create_single_integrator_barrier_certificate, with unsafe_barrier_gain for pairs
    already closer than safety_radius."""
    name = "create_single_integrator_barrier_certificate2"
    _check_gains(name, barrier_gain, safety_radius, magnitude_limit, unsafe_barrier_gain)
    return _si(name, barrier_gain, safety_radius, magnitude_limit, None, unsafe_barrier_gain)


def _uni(function, barrier_gain, safety_radius, projection_distance, boundary_points=None,
         unsafe_gain=0.0):
    # Upstream passes safety_radius + projection_distance to the SI certificate, with the SI
    # default speed limit (0.2), and maps back with an omega cap of pi.
    create_si_to_uni_mapping(projection_distance=projection_distance)
    create_uni_to_si_dynamics(projection_distance=projection_distance)
    spacing = safety_radius + projection_distance
    box = None if boundary_points is None else np.asarray(boundary_points, dtype=float)

    def f(dxu, x):
        _check_inputs(function, dxu, x, 3, "the unicycle velocities (dxu)",
                      "the robot states (x)")
        u, _ = _kernels.uni_barrier(dxu, x, projection_distance, spacing, barrier_gain, False,
                                    None, box, None, 0.2, np.pi, unsafe_gain)
        return u

    return f


def _check_uni(function, barrier_gain, safety_radius, projection_distance, magnitude_limit,
               unsafe_gain=None):
    assert isinstance(projection_distance, (int, float)), (
        f"In the function {function}, the projection distance (projection_distance) must be an "
        f"integer or float. Received type {type(projection_distance).__name__}.")
    assert projection_distance > 0, (f"In the function {function}, the projection distance "
                                     f"(projection_distance) must be positive. Received "
                                     f"{projection_distance!r}.")
    _check_gains(function, barrier_gain, safety_radius, magnitude_limit, unsafe_gain)


def create_unicycle_barrier_certificate(barrier_gain=100, safety_radius=0.12,
                                        projection_distance=0.05, magnitude_limit=0.2):
    """f(dxu 2xN, x 3xN) -> safe dxu: the SI certificate on the points projection_distance
    ahead, kept safety_radius + projection_distance apart."""
    name = "create_unicycle_barrier_certificate"
    _check_uni(name, barrier_gain, safety_radius, projection_distance, magnitude_limit)
    return _uni(name, barrier_gain, safety_radius, projection_distance)


def create_unicycle_barrier_certificate_with_boundary(
        barrier_gain=100, safety_radius=0.12, projection_distance=0.05, magnitude_limit=0.2,
        boundary_points=np.array([-1.6, 1.6, -1.0, 1.0])):
    """As create_unicycle_barrier_certificate, plus the boundary rows."""
    name = "create_unicycle_barrier_certificate_with_boundary"
    _check_uni(name, barrier_gain, safety_radius, projection_distance, magnitude_limit)
    return _uni(name, barrier_gain, safety_radius, projection_distance, boundary_points)


def create_unicycle_barrier_certificate2(barrier_gain=500, unsafe_barrier_gain=1e6,
                                         safety_radius=0.12, projection_distance=0.05,
                                         magnitude_limit=0.2):
    """As create_unicycle_barrier_certificate, with unsafe_barrier_gain inside the unsafe set."""
    name = "create_unicycle_barrier_certificate2"
    _check_uni(name, barrier_gain, safety_radius, projection_distance, magnitude_limit,
               unsafe_barrier_gain)
    return _uni(name, barrier_gain, safety_radius, projection_distance, None,
                unsafe_barrier_gain)


# ---- Differential-drive ("robust") certificates: a QP over the wheel speeds -------------------

def robust_barrier_qp(dxu, x, obstacles, disturbance, wheel_vel_limit, base_length,
                      wheel_radius, projection_distance, barrier_gain, safety_radius,
                      boundary_points=None):
    """The wheel-speed QP of the differential-drive certificates: with M_i D the map from robot
    i's wheel speeds to its look-ahead point's velocity, pair rows 2 d'(M_i D w_i - M_j D w_j)
    >= -gamma h^3 - (worst case of the disturbance box on each side), the same against obstacle
    points, optional boundary rows (margin safety_radius/2, gain 0.4 gamma), and |wheel| <=
    wheel_vel_limit; the objective is the look-ahead velocity error |L (w - w_hat)|^2."""
    n = dxu.shape[1]
    d = projection_distance
    D = np.array([[wheel_radius / 2, wheel_radius / 2],
                  [-wheel_radius / base_length, wheel_radius / base_length]])
    disturb = np.array([[-disturbance, -disturbance, disturbance, disturbance],
                        [-disturbance, disturbance, disturbance, -disturbance]])
    c, s = np.cos(x[2, :]), np.sin(x[2, :])
    points = x[:2, :] + d * np.vstack([c, s])
    maps = [np.array([[c[i], -d * s[i]], [s[i], d * c[i]]]) @ D for i in range(n)]
    rows, bounds = [], []

    def worst(gradient):
        return np.min(gradient @ disturb)

    for i in range(n - 1):
        for j in range(i + 1, n):
            diff = points[:, i] - points[:, j]
            h = diff @ diff - safety_radius ** 2
            gi, gj = 2 * diff @ maps[i], -2 * diff @ maps[j]
            row = np.zeros(2 * n)
            row[2 * i:2 * i + 2], row[2 * j:2 * j + 2] = gi, gj
            rows.append(row)
            bounds.append(-barrier_gain * h ** 3 - worst(gi) - worst(gj))
    if obstacles is not None and np.size(obstacles) != 0:
        for i in range(n):
            for k in range(obstacles.shape[1]):
                diff = points[:, i] - obstacles[:, k]
                h = diff @ diff - safety_radius ** 2
                gi = 2 * diff @ maps[i]
                row = np.zeros(2 * n)
                row[2 * i:2 * i + 2] = gi
                rows.append(row)
                bounds.append(-barrier_gain * h ** 3 - worst(gi))
    if boundary_points is not None:
        bp, m, k = boundary_points, safety_radius / 2, 0.4 * barrier_gain
        for i in range(n):
            for axis, sign, distance in ((1, -1, bp[3] - m - points[1, i]),
                                         (1, 1, -bp[2] - m + points[1, i]),
                                         (0, -1, bp[1] - m - points[0, i]),
                                         (0, 1, -bp[0] - m + points[0, i])):
                row = np.zeros(2 * n)
                row[2 * i:2 * i + 2] = sign * maps[i][axis, :]
                rows.append(row)
                bounds.append(-k * distance ** 3)
    eye = np.eye(2 * n)
    A = np.vstack(rows + [-eye, eye]) if rows else np.vstack([-eye, eye])
    b = np.concatenate([bounds, np.full(4 * n, -wheel_vel_limit)])
    L_all = np.kron(np.eye(n), np.array([[1, 0], [0, d]]) @ D)
    wheels = np.linalg.inv(D) @ dxu
    w_hat = np.reshape(wheels, 2 * n, order="F")
    H = 2 * L_all.T @ L_all
    f = -2 * (L_all.T @ L_all) @ w_hat
    w, _ = _kernels.qp(H, f, -A, -b)  # A w >= b as -A w <= -b
    return D @ np.reshape(w, (2, n), order="F")


def create_unicycle_differential_drive_barrier_certificate(
        max_num_obstacle_points=100, max_num_robots=30, disturbance=5, wheel_vel_limit=12.5,
        base_length=0.105, wheel_radius=0.016, projection_distance=0.05, barrier_gain=150,
        safety_radius=0.17):
    """f(dxu, x, obstacles=np.empty(0)) -> safe dxu from the robust wheel-speed QP."""

    def robust_barriers(dxu, x, obstacles=np.empty(0)):
        return robust_barrier_qp(dxu, x, obstacles, disturbance, wheel_vel_limit, base_length,
                                 wheel_radius, projection_distance, barrier_gain, safety_radius)

    return robust_barriers


def create_unicycle_differential_drive_barrier_certificate_with_boundary(
        max_num_obstacle_points=100, max_num_robots=30, disturbance=5, wheel_vel_limit=12.5,
        base_length=0.105, wheel_radius=0.016, projection_distance=0.05, barrier_gain=150,
        safety_radius=0.17, boundary_points=np.array([-1.6, 1.6, -1.0, 1.0])):
    """As create_unicycle_differential_drive_barrier_certificate, plus the boundary rows."""

    def robust_barriers(dxu, x, obstacles=np.empty(0)):
        return robust_barrier_qp(dxu, x, obstacles, disturbance, wheel_vel_limit, base_length,
                                 wheel_radius, projection_distance, barrier_gain, safety_radius,
                                 boundary_points)

    return robust_barriers
