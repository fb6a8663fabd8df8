"""Barrier certificates (rps.utilities.barrier_certificates, V2) at the exact QP optimum.

Each certificate solves min |u - u_hat|^2 subject to the reference's rows (pairs i < j, then the
boundary rows, then eight octagon speed rows per robot) with endure's Goldfarb-Idnani solver
(C++), where upstream calls cvxopt at reltol/feastol 1e-2. A QP that has no solution warns and
commands zero velocity to every robot, as upstream does.
"""

import warnings

import numpy as np

from endure._endure import rps as _kernels
from endure.rps.utilities.transformations import create_si_to_uni_mapping, \
    create_uni_to_si_mapping

_ARENA = np.array([-1.6, 1.6, -1.0, 1.0])
_SI_BOX = np.array([-1.7, 1.7, -1.1, 1.1])


def _solve_qp(N: int, vhat: np.ndarray, A: np.ndarray, b: np.ndarray):
    """min |v - vhat|^2 s.t. A v <= b over the stacked SI velocities (robot k owns entries 2k
    and 2k+1): the 2 x N optimum, or None if the QP has no solution."""
    A = np.asarray(A, dtype=float)
    b = np.asarray(b, dtype=float).reshape(-1)
    f = -np.asarray(vhat, dtype=float).reshape(-1, order="F")
    try:
        x, status = _kernels.qp(np.eye(2 * N), f, A.reshape(len(b), 2 * N), b)
    except Exception:
        return None
    if status != "optimal":
        return None
    return np.reshape(x, (2, N), order="F")


def _optimal_or_zero(solved, message):
    """The QP's velocities, or zero velocities and upstream's warning when it failed."""
    u, status = solved
    if status != "optimal":
        warnings.warn(message)
        return np.zeros_like(u)
    return u


def _octagon(limit, first_row_bare):
    bound = limit * np.cos(np.pi / 8)
    return (float(limit) if first_row_bare else bound, bound)


def _boundary(boundary_points, default):
    if boundary_points is None:
        return default
    return np.asarray(boundary_points, dtype=float)


def create_si_barrier_certificate(safety_radius=0.15, barrier_gain=100.0, magnitude_limit=0.2):
    """f(dxi 2xN, x 2xN or 3xN) -> safe dxi: pairs stay safety_radius apart, speeds inside the
    octagon of magnitude_limit (its +x row at the bare limit, as upstream's)."""
    octagon = _octagon(magnitude_limit, True)

    def barrier_certificate(dxi, x):
        n = dxi.shape[1]
        if n < 2:
            return dxi
        u = _kernels.si_barrier(dxi, x[:2, :n], safety_radius, barrier_gain, octagon)
        return _optimal_or_zero(
            u, "create_si_barrier_certificate: QP failed. Commanding zero velocities.")

    return barrier_certificate


def create_si_barrier_certificate_with_boundary(safety_radius=0.15, barrier_gain=100.0,
                                                magnitude_limit=0.2, boundary_points=None):
    """As create_si_barrier_certificate, plus four rows per robot keeping it safety_radius/2
    inside boundary_points [x_min, x_max, y_min, y_max] (default [-1.7, 1.7, -1.1, 1.1])."""
    octagon = _octagon(magnitude_limit, False)
    box = _boundary(boundary_points, _SI_BOX)

    def barrier_certificate(dxi, x):
        n = dxi.shape[1]
        if n < 2:
            return dxi
        u = _kernels.si_barrier(dxi, x[:2, :n], safety_radius, barrier_gain, octagon, box)
        return _optimal_or_zero(u, "create_si_barrier_certificate_with_boundary: QP failed. "
                                "Commanding zero velocities.")

    return barrier_certificate


def create_uni_barrier_certificate(barrier_gain=100.0, safety_radius=0.15,
                                   projection_distance=0.05, velocity_magnitude_limit=0.2):
    """f(dxu 2xN, x 3xN) -> safe dxu: the SI barrier on the points projection_distance ahead,
    kept safety_radius + 2 projection_distance apart, mapped back without an omega cap."""
    create_si_to_uni_mapping(projection_distance=projection_distance)  # argument checks
    create_uni_to_si_mapping(projection_distance=projection_distance)
    spacing = safety_radius + 2 * projection_distance
    octagon = _octagon(velocity_magnitude_limit, True)

    def barrier_unicycle(dxu, x):
        n = dxu.shape[1]
        if n < 2:
            return dxu
        u = _kernels.uni_barrier(dxu, x[:, :n], projection_distance, spacing, barrier_gain, True,
                                 octagon)
        return _optimal_or_zero(u, "create_uni_barrier_certificate: Safety QP failed. "
                                "Commanding zero velocities.")

    return barrier_unicycle


def create_uni_barrier_certificate_with_boundary(safety_radius=0.12, barrier_gain=150.0,
                                                 projection_distance=0.03,
                                                 velocity_magnitude_limit=0.2,
                                                 boundary_points=None):
    """f(dxu, x, obstacles=None) -> safe dxu: as create_uni_barrier_certificate, plus the
    boundary rows (default: the arena). `obstacles` (2 x M points) join the QP as agents whose
    nominal velocity is zero."""
    create_si_to_uni_mapping(projection_distance=projection_distance)
    create_uni_to_si_mapping(projection_distance=projection_distance)
    spacing = safety_radius + 2 * projection_distance
    octagon = _octagon(velocity_magnitude_limit, False)
    box = _boundary(boundary_points, _ARENA)

    def barrier_unicycle(dxu, x, obstacles=None):
        n = dxu.shape[1]
        if n < 2:
            return dxu
        if obstacles is not None and obstacles.size == 0:
            obstacles = None
        u = _kernels.uni_barrier(dxu, x[:, :n], projection_distance, spacing, barrier_gain, True,
                                 octagon, box, obstacles)
        return _optimal_or_zero(u, "create_uni_barrier_certificate_with_boundary: Safety QP "
                                "failed. Commanding zero velocities.")

    return barrier_unicycle

