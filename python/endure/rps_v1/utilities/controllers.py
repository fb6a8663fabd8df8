"""Position and pose controllers (classic rps.utilities.controllers)."""

import numpy as np

from endure._endure import rps as _kernels
from endure._rps_common import goal_frame_errors
from endure.rps_v1.utilities.transformations import *  # noqa: F401,F403 (upstream re-exports)
from endure.rps_v1.utilities.transformations import create_si_to_uni_dynamics


def _number(value, name, function, positive=True):
    assert isinstance(value, (int, float)), (f"In the function {function}, {name} must be an "
                                             f"integer or float. Received type "
                                             f"{type(value).__name__}.")
    if positive:
        assert value > 0, f"In the function {function}, {name} must be positive. Received {value!r}."
    else:
        assert value >= 0, (f"In the function {function}, {name} must not be negative. "
                            f"Received {value!r}.")


def _inputs(states, rows, goals, goal_rows, function):
    for value, want, what in ((states, rows, "robot states"), (goals, goal_rows, "goals")):
        assert isinstance(value, np.ndarray), (f"In the function created by {function}, the "
                                               f"{what} must be a numpy array. Received type "
                                               f"{type(value).__name__}.")
        assert value.shape[0] == want, (f"In the function created by {function}, the {what} "
                                        f"must have {want} rows. Received dimension "
                                        f"{value.shape[0]}.")
    assert states.shape[1] == goals.shape[1], (
        f"In the function created by {function}, the number of robot states must equal the "
        f"number of goals. Received a {states.shape[0]} x {states.shape[1]} state array and a "
        f"{goals.shape[0]} x {goals.shape[1]} goal array.")


def create_si_position_controller(x_velocity_gain=1, y_velocity_gain=1,
                                  velocity_magnitude_limit=0.15):
    """f(xi 2xN, positions 2xN) -> dxi = gains (positions - xi), scaled down to
    velocity_magnitude_limit where faster."""
    name = "create_si_position_controller"
    _number(x_velocity_gain, "the x linear velocity gain (x_velocity_gain)", name)
    _number(y_velocity_gain, "the y linear velocity gain (y_velocity_gain)", name)
    _number(velocity_magnitude_limit, "the velocity magnitude limit (velocity_magnitude_limit)",
            name, positive=False)

    kx, ky = float(x_velocity_gain), float(y_velocity_gain)
    limit = float(velocity_magnitude_limit)

    def si_position_controller(xi, positions):
        _inputs(xi, 2, positions, 2, name)
        return _kernels.si_position_controller(xi, positions, kx, ky, limit, True)

    return si_position_controller


def _si_position_numpy(xi, positions, x_velocity_gain, y_velocity_gain, limit):
    """The classic SI position controller in numpy, as the kernel computes it (for the tests)."""
    dxi = np.zeros((2, xi.shape[1]))
    dxi[0][:] = x_velocity_gain * (positions[0][:] - xi[0][:])
    dxi[1][:] = y_velocity_gain * (positions[1][:] - xi[1][:])
    norms = np.linalg.norm(dxi, axis=0)
    over = norms > limit
    dxi[:, over] *= limit / norms[over]
    return dxi


def create_clf_unicycle_position_controller(linear_velocity_gain=0.8, angular_velocity_gain=3):
    """f(states 3xN, positions 2xN) -> dxu: v = k_v rho cos(phi - theta),
    omega = k_w rho sin(phi - theta), phi the bearing and rho the distance to the goal."""
    name = "create_clf_unicycle_position_controller"
    _number(linear_velocity_gain, "the linear velocity gain (linear_velocity_gain)", name,
            positive=False)
    _number(angular_velocity_gain, "the angular velocity gain (angular_velocity_gain)", name,
            positive=False)

    def position_uni_clf_controller(states, positions):
        _inputs(states, 3, positions, 2, name)
        error = positions - states[:2][:]
        bearing = np.arctan2(error[1][:], error[0][:])
        dist = np.linalg.norm(error, axis=0)
        dxu = np.zeros((2, states.shape[1]))
        dxu[0][:] = linear_velocity_gain * dist * np.cos(bearing - states[2][:])
        dxu[1][:] = angular_velocity_gain * dist * np.sin(bearing - states[2][:])
        return dxu

    return position_uni_clf_controller


def create_clf_unicycle_pose_controller(approach_angle_gain=1, desired_angle_gain=2.7,
                                        rotation_error_gain=1):
    """f(states 3xN, poses 3xN) -> dxu: the control-Lyapunov pose law in the goal frame,
    v = gamma rho cos(alpha), omega = k alpha + gamma (cos(alpha) sin(alpha) / alpha)
    (alpha + h theta). Unsaturated; alpha = 0 gives NaN, as upstream."""
    gamma, k, h = approach_angle_gain, desired_angle_gain, rotation_error_gain

    def pose_uni_clf_controller(states, poses):
        rho, theta, alpha = goal_frame_errors(states, poses)
        ca, sa = np.cos(alpha), np.sin(alpha)
        dxu = np.zeros((2, states.shape[1]))
        dxu[0, :] = gamma * rho * ca
        with np.errstate(invalid="ignore", divide="ignore"):
            dxu[1, :] = k * alpha + gamma * ((ca * sa) / alpha) * (alpha + h * theta)
        return dxu

    return pose_uni_clf_controller


def create_hybrid_unicycle_pose_controller(linear_velocity_gain=1, angular_velocity_gain=2,
                                           velocity_magnitude_limit=0.15,
                                           angular_velocity_limit=np.pi, position_error=0.05,
                                           position_epsilon=0.03, rotation_error=0.05):
    """f(states, poses, approach_state=np.empty([0, 0])) -> dxu: drive straight to the
    position (SI vector capped at velocity_magnitude_limit), then turn on the spot
    (omega = angular_velocity_gain * heading error). The phase is not kept between calls."""
    si_to_uni = create_si_to_uni_dynamics(linear_velocity_gain=linear_velocity_gain,
                                          angular_velocity_limit=angular_velocity_limit)

    def pose_uni_hybrid_controller(states, poses, approach_state=np.empty([0, 0])):
        n = states.shape[1]
        dxu = np.zeros((2, n))
        if approach_state.shape[1] != n:
            approach_state = np.ones(n)
        for i in range(n):
            error = poses[2, i] - states[2, i]
            error = np.arctan2(np.sin(error), np.cos(error))
            dxi = poses[:2, [i]] - states[:2, [i]]
            dist = np.linalg.norm(dxi)
            if dist > (position_error - position_epsilon) and approach_state[i]:
                if dist > velocity_magnitude_limit:
                    dxi = velocity_magnitude_limit * dxi / dist
                dxu[:, [i]] = si_to_uni(dxi, states[:, [i]])
            elif np.absolute(error) > rotation_error:
                approach_state[i] = 0
                if dist > position_error:
                    # Upstream rebinds the whole state to 1 here (not entry i), so a later
                    # robot's lookup fails as it does upstream; kept for the same behaviour.
                    approach_state = 1
                dxu[0, i] = 0
                dxu[1, i] = angular_velocity_gain * error
        return dxu

    return pose_uni_hybrid_controller
