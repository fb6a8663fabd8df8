"""Single-integrator <-> unicycle mappings (rps.utilities.transformations, V2).

Each factory checks its arguments and returns closures over 2 x N / 3 x N arrays, one column
per robot. The arithmetic follows the reference's per-robot expressions term by term, so the
vectorised results equal it to the last bit.
"""

import numpy as np

from endure._endure import rps as _kernels
from endure._rps_common import wrap_angle


def _positive_number(value, name):
    assert isinstance(value, (int, float)) and value > 0, f"{name} must be a positive number."


def _check_columns(a, rows, b, b_rows, a_name, b_name):
    m, n = a.shape
    mb, nb = b.shape
    assert m == rows, f"{a_name} must be {rows}xN. Got {m}x{n}."
    assert mb == b_rows, f"{b_name} must be {b_rows}xN. Got {mb}x{nb}."
    assert n == nb, (f"{a_name} and {b_name} must have the same number of columns "
                     f"({n} vs {nb}).")


def create_si_to_uni_dynamics(linear_velocity_gain=1, angular_velocity_limit=np.pi):
    """SI velocities to unicycle commands: v = k_v (heading . dxi), omega = limit *
    angle(dxi relative to the heading) / (pi/2). Returns f(dxi, states) -> dxu."""
    _positive_number(linear_velocity_gain, "linear_velocity_gain")
    assert isinstance(angular_velocity_limit, (int, float)) and angular_velocity_limit >= 0, \
        "angular_velocity_limit must be non-negative."
    gain = float(linear_velocity_gain)
    limit = float(angular_velocity_limit)

    def si_to_uni(dxi, states):
        _check_columns(dxi, 2, states, 3, "dxi", "states")
        return _kernels.si_to_uni_dynamics(dxi, states, gain, limit, False)

    return si_to_uni


def _si_to_uni_numpy(dxi, states, gain, limit):
    """create_si_to_uni_dynamics in numpy, as the kernel computes it (for the tests)."""
    c = np.cos(states[2, :])
    s = np.sin(states[2, :])
    along = c * dxi[0, :] + s * dxi[1, :]
    across = -s * dxi[0, :] + c * dxi[1, :]
    return np.vstack([gain * along, limit * np.arctan2(across, along) / (np.pi / 2)])


def create_si_to_uni_dynamics_with_backwards_motion(linear_velocity_gain=1,
                                                    angular_velocity_limit=np.pi):
    """As create_si_to_uni_dynamics, but a robot whose heading is more than 90 degrees off the
    desired direction drives backwards (its effective heading turned by pi)."""
    _positive_number(linear_velocity_gain, "linear_velocity_gain")
    assert isinstance(angular_velocity_limit, (int, float)) and angular_velocity_limit >= 0, \
        "angular_velocity_limit must be non-negative."
    gain = linear_velocity_gain
    limit = angular_velocity_limit

    def si_to_uni(dxi, states):
        _check_columns(dxi, 2, states, 3, "dxi", "states")
        error = wrap_angle(np.arctan2(dxi[1, :], dxi[0, :]) - states[2, :])
        forward = (error > -np.pi / 2) & (error < np.pi / 2)
        heading = np.where(forward, states[2, :], wrap_angle(states[2, :] + np.pi))
        c = np.cos(heading)
        s = np.sin(heading)
        v = gain * (c * dxi[0, :] + s * dxi[1, :])
        across = -s * dxi[0, :] + c * dxi[1, :]
        dxu = np.empty((2, dxi.shape[1]))
        dxu[1, :] = limit * np.arctan2(across, v) / (np.pi / 2)
        dxu[0, :] = np.where(forward, v, -v)
        return dxu

    return si_to_uni


def create_si_to_uni_mapping(projection_distance=0.05):
    """The look-ahead point d ahead of each robot as an SI agent. Returns (si_to_uni_dyn,
    uni_to_si_states): f(dxi, states) -> dxu = diag(1, 1/d) R(theta)' dxi, and
    f(states) -> points (x, y) + d (cos theta, sin theta). No omega cap."""
    _positive_number(projection_distance, "projection_distance")
    d = projection_distance
    inv_d = 1 / d

    def si_to_uni(dxi, states):
        _check_columns(dxi, 2, states, 3, "dxi", "states")
        c = np.cos(states[2, :])
        s = np.sin(states[2, :])
        dxu = np.empty((2, dxi.shape[1]))
        dxu[0, :] = c * dxi[0, :] + s * dxi[1, :]
        dxu[1, :] = (inv_d * -s) * dxi[0, :] + (inv_d * c) * dxi[1, :]
        return dxu

    def uni_to_si(states):
        assert states.shape[0] == 3, \
            f"states must be 3xN. Got {states.shape[0]}x{states.shape[1]}."
        return states[0:2, :] + d * np.array([np.cos(states[2, :]), np.sin(states[2, :])])

    return si_to_uni, uni_to_si


def create_uni_to_si_mapping(projection_distance=0.05):
    """The inverse pair. Returns (uni_to_si_dyn, si_to_uni_states): f(dxu, states) -> dxi =
    R(theta) diag(1, d) dxu, and f(uni_states, si_states) -> si_states - d (cos, sin)."""
    _positive_number(projection_distance, "projection_distance")
    d = projection_distance

    def uni_to_si(dxu, states):
        _check_columns(dxu, 2, states, 3, "dxu", "states")
        c = np.cos(states[2, :])
        s = np.sin(states[2, :])
        dxi = np.empty((2, dxu.shape[1]))
        dxi[0, :] = c * dxu[0, :] + (-s * d) * dxu[1, :]
        dxi[1, :] = s * dxu[0, :] + (c * d) * dxu[1, :]
        return dxi

    def si_to_uni(uni_states, si_states):
        _check_columns(uni_states, 3, si_states, 2, "uni_states", "si_states")
        return si_states[0:2, :] - d * np.array([np.cos(uni_states[2, :]),
                                                 np.sin(uni_states[2, :])])

    return uni_to_si, si_to_uni
