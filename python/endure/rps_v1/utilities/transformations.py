"""Single-integrator <-> unicycle mappings (classic rps.utilities.transformations)."""

import numpy as np

from endure._endure import rps as _kernels


def _number(value, name, function):
    assert isinstance(value, (int, float)), (f"In the function {function}, {name} must be an "
                                             f"integer or float. Received type "
                                             f"{type(value).__name__}.")


def _check_array(value, rows, name, function):
    assert isinstance(value, np.ndarray), (f"In the function created by {function}, {name} must "
                                           f"be a numpy array. Received type "
                                           f"{type(value).__name__}.")
    assert value.shape[0] == rows, (f"In the function created by {function}, {name} must have "
                                    f"{rows} rows. Received dimension {value.shape[0]}.")


def _same_columns(a, b, function):
    assert a.shape[1] == b.shape[1], (f"In the function created by {function}, the inputs must "
                                      f"have one column per robot. Received {a.shape[0]} x "
                                      f"{a.shape[1]} and {b.shape[0]} x {b.shape[1]} arrays.")


def create_si_to_uni_dynamics(linear_velocity_gain=1, angular_velocity_limit=np.pi):
    """f(dxi 2xN, poses 3xN) -> dxu: v = k_v (cos th dx + sin th dy), omega = limit *
    atan2(-sin th dx + cos th dy, v) / (pi/2)."""
    name = "create_si_to_uni_dynamics"
    _number(linear_velocity_gain, "the linear velocity gain (linear_velocity_gain)", name)
    _number(angular_velocity_limit, "the angular velocity limit (angular_velocity_limit)", name)
    assert linear_velocity_gain > 0, (f"In the function {name}, the linear velocity gain "
                                      f"(linear_velocity_gain) must be positive. Received "
                                      f"{linear_velocity_gain!r}.")
    assert angular_velocity_limit >= 0, (f"In the function {name}, the angular velocity limit "
                                         f"(angular_velocity_limit) must not be negative. "
                                         f"Received {angular_velocity_limit!r}.")

    gain, limit = float(linear_velocity_gain), float(angular_velocity_limit)

    def si_to_uni_dyn(dxi, poses):
        _check_array(dxi, 2, "the single integrator velocity inputs (dxi)", name)
        _check_array(poses, 3, "the current robot poses (poses)", name)
        _same_columns(dxi, poses, name)
        return _kernels.si_to_uni_dynamics(dxi, poses, gain, limit, True)

    return si_to_uni_dyn


def _si_to_uni_numpy(dxi, poses, gain, limit):
    """create_si_to_uni_dynamics in numpy, as the kernel computes it (for the tests)."""
    c = np.cos(poses[2, :])
    s = np.sin(poses[2, :])
    v = gain * (c * dxi[0, :] + s * dxi[1, :])
    return np.vstack([v, limit * np.arctan2(-s * dxi[0, :] + c * dxi[1, :], v) / (np.pi / 2)])


def create_si_to_uni_dynamics_with_backwards_motion(linear_velocity_gain=1,
                                                    angular_velocity_limit=np.pi):
    """The classic API's backwards variant: the same mapping as create_si_to_uni_dynamics."""
    return create_si_to_uni_dynamics(linear_velocity_gain, angular_velocity_limit)


def create_si_to_uni_mapping(projection_distance=0.05, angular_velocity_limit=np.pi):
    """The point projection_distance ahead as an SI agent: (si_to_uni_dyn, uni_to_si_states),
    dxu = (cos dx + sin dy, (1/d)(-sin dx + cos dy)) with omega clamped to the limit."""
    name = "create_si_to_uni_mapping"
    _number(projection_distance, "the projection distance (projection_distance)", name)
    _number(angular_velocity_limit, "the angular velocity limit (angular_velocity_limit)", name)
    assert projection_distance > 0, (f"In the function {name}, the projection distance "
                                     f"(projection_distance) must be positive. Received "
                                     f"{projection_distance!r}.")
    assert angular_velocity_limit >= 0, (f"In the function {name}, the angular velocity limit "
                                         f"(angular_velocity_limit) must not be negative. "
                                         f"Received {angular_velocity_limit!r}.")
    d = projection_distance
    limit = angular_velocity_limit

    def si_to_uni_dyn(dxi, poses):
        _check_array(dxi, 2, "the single integrator velocity inputs (dxi)", name)
        _check_array(poses, 3, "the current robot poses (poses)", name)
        _same_columns(dxi, poses, name)
        c = np.cos(poses[2, :])
        s = np.sin(poses[2, :])
        dxu = np.zeros((2, dxi.shape[1]))
        dxu[0, :] = c * dxi[0, :] + s * dxi[1, :]
        dxu[1, :] = (1 / d) * (-s * dxi[0, :] + c * dxi[1, :])
        dxu[1, dxu[1, :] > limit] = limit
        dxu[1, dxu[1, :] < -limit] = -limit
        return dxu

    def uni_to_si_states(poses):
        si = np.zeros((2, poses.shape[1]))
        si[0, :] = poses[0, :] + d * np.cos(poses[2, :])
        si[1, :] = poses[1, :] + d * np.sin(poses[2, :])
        return si

    return si_to_uni_dyn, uni_to_si_states


def create_uni_to_si_dynamics(projection_distance=0.05):
    """f(dxu, poses) -> dxi, the velocity of the point projection_distance ahead."""
    name = "create_uni_to_si_dynamics"
    _number(projection_distance, "the projection distance (projection_distance)", name)
    assert projection_distance > 0, (f"In the function {name}, the projection distance "
                                     f"(projection_distance) must be positive. Received "
                                     f"{projection_distance!r}.")
    d = projection_distance

    def uni_to_si_dyn(dxu, poses):
        _check_array(dxu, 2, "the unicycle velocity inputs (dxu)", name)
        _check_array(poses, 3, "the current robot poses (poses)", name)
        _same_columns(dxu, poses, name)
        c = np.cos(poses[2, :])
        s = np.sin(poses[2, :])
        dxi = np.zeros((2, dxu.shape[1]))
        dxi[0, :] = c * dxu[0, :] - d * s * dxu[1, :]
        dxi[1, :] = s * dxu[0, :] + d * c * dxu[1, :]
        return dxi

    return uni_to_si_dyn
