"""Position and pose controllers (rps.utilities.controllers, V2), vectorised over robots with the
reference's per-robot arithmetic."""

import numpy as np

from endure._endure import rps as _kernels
from endure._rps_common import goal_frame_errors, wrap_angle
from endure.rps.utilities.transformations import *  # noqa: F401,F403 (upstream re-exports them)
from endure.rps.utilities.transformations import create_si_to_uni_dynamics, \
    create_si_to_uni_mapping


def create_si_position_controller(x_velocity_gain=0.8, y_velocity_gain=0.8,
                                  velocity_magnitude_limit=0.15):
    """f(states 2xN, poses 2xN) -> dxi = diag(kx, ky)(poses - states), each column's norm
    capped at velocity_magnitude_limit."""
    for value, name in ((x_velocity_gain, "x_velocity_gain"), (y_velocity_gain, "y_velocity_gain")):
        assert isinstance(value, (int, float)) and value > 0, f"{name} must be a positive number."
    assert isinstance(velocity_magnitude_limit, (int, float)) and velocity_magnitude_limit >= 0, \
        "velocity_magnitude_limit must be non-negative."
    kx, ky, limit = float(x_velocity_gain), float(y_velocity_gain), float(velocity_magnitude_limit)

    def position_controller_si(states, poses):
        assert states.shape[0] == 2, "states must be 2xN."
        assert poses.shape[0] == 2, "poses must be 2xN."
        assert poses.shape[1] == states.shape[1], \
            "states and poses must have the same number of columns."
        return _kernels.si_position_controller(states, poses, kx, ky, limit, False)

    return position_controller_si


def _si_position_numpy(states, poses, x_velocity_gain, y_velocity_gain, limit):
    """The SI position controller in numpy, as the kernel computes it (for the tests)."""
    dx = np.diag([x_velocity_gain, y_velocity_gain]) @ (poses - states)
    norms = np.linalg.norm(dx, axis=0)
    over = norms > limit
    dx[:, over] = limit * dx[:, over] / norms[over]
    return dx


def create_uni_position_controller(x_velocity_gain=0.8, y_velocity_gain=0.8,
                                   velocity_magnitude_limit=0.15, projection_distance=0.03):
    """f(states 3xN, poses 2xN) -> dxu: the SI controller on the look-ahead point, mapped back
    with create_si_to_uni_mapping(projection_distance)."""
    si_controller = create_si_position_controller(x_velocity_gain, y_velocity_gain,
                                                  velocity_magnitude_limit)
    si_to_uni, uni_to_si_states = create_si_to_uni_mapping(projection_distance=projection_distance)

    def position_controller_uni(states, poses):
        assert states.shape[0] == 3, "states must be 3xN."
        assert poses.shape[0] == 2, "poses must be 2xN."
        assert poses.shape[1] == states.shape[1], \
            "states and poses must have the same number of columns."
        return si_to_uni(si_controller(uni_to_si_states(states), poses), states)

    return position_controller_uni


def create_pose_controller_clf(approach_angle_gain=1, desired_angle_gain=2.7,
                               rotation_error_gain=1, wheel_velocity_limit=10.0,
                               wheel_radius=0.016, base_length=0.105):
    """Control-Lyapunov pose controller: f(states 3xN, poses 3xN) -> dxu. In the goal's frame,
    v = gamma rho cos(alpha), omega = k alpha + gamma cos(alpha) sinc(alpha)(alpha + h theta);
    a command whose faster wheel exceeds wheel_velocity_limit is scaled down to it."""
    gamma = approach_angle_gain
    k = desired_angle_gain
    h = rotation_error_gain
    wheels = np.linalg.inv(np.array([[wheel_radius / 2, wheel_radius / 2],
                                     [-wheel_radius / base_length, wheel_radius / base_length]]))

    def controller_clf(states, poses):
        assert states.shape[0] == 3, "states must be 3xN."
        assert poses.shape[0] == 3, "poses must be 3xN."
        assert poses.shape[1] == states.shape[1], \
            "states and poses must have the same number of columns."
        rho, theta, alpha = goal_frame_errors(states, poses)
        ca = np.cos(alpha)
        sa = np.sin(alpha)
        small = np.abs(alpha) < 1e-6
        sinc = np.where(small, 1.0, sa / np.where(small, 1.0, alpha))
        dxu = np.empty((2, states.shape[1]))
        dxu[0, :] = gamma * rho * ca
        dxu[1, :] = k * alpha + gamma * (ca * sinc) * (alpha + h * theta)
        left = wheels[0, 0] * dxu[0, :] + wheels[0, 1] * dxu[1, :]
        right = wheels[1, 0] * dxu[0, :] + wheels[1, 1] * dxu[1, :]
        fastest = np.maximum(np.abs(left), np.abs(right))
        over = fastest > wheel_velocity_limit
        if over.any():
            dxu[:, over] = dxu[:, over] * (wheel_velocity_limit / fastest[over])
        return dxu

    return controller_clf


def create_pose_controller_hybrid(linear_velocity_gain=0.8, angular_velocity_limit=np.pi,
                                  velocity_magnitude_limit=0.15, position_error=0.03,
                                  position_epsilon=0.01, rotation_error=0.05):
    """Two-phase pose controller: approach the position (SI vector capped at
    velocity_magnitude_limit, through create_si_to_uni_dynamics), then turn on the spot
    (omega = 2 heading error) until within rotation_error. f(states, poses) -> dxu keeps each
    robot's phase between calls (reset whenever the robot count changes);
    f(states, poses, in_approach_state) uses and returns the caller's: (dxu, approach_state)."""
    si_to_uni = create_si_to_uni_dynamics(linear_velocity_gain=linear_velocity_gain,
                                          angular_velocity_limit=angular_velocity_limit)
    memory = {"approach_state": np.array([])}

    def controller_hybrid(states, poses, in_approach_state=None):
        n = states.shape[1]
        if in_approach_state is not None:
            approach = in_approach_state
        else:
            if memory["approach_state"].shape[0] != n:
                memory["approach_state"] = np.ones(n)
            approach = memory["approach_state"]
        vec = poses[:2, :] - states[:2, :]
        dist = np.sqrt(vec[0, :] * vec[0, :] + vec[1, :] * vec[1, :])
        error = wrap_angle(poses[2, :] - states[2, :])
        approaching = (np.asarray(approach) != 0) & (dist > position_error - position_epsilon)
        rotating = ~approaching & (np.abs(error) > rotation_error)
        dxu = np.zeros((2, n))
        if approaching.any():
            step = vec[:, approaching]
            far = dist[approaching] > velocity_magnitude_limit
            step[:, far] = velocity_magnitude_limit * step[:, far] / dist[approaching][far]
            dxu[:, approaching] = si_to_uni(step, states[:, approaching])
        if rotating.any():
            approach[rotating] = np.where(dist[rotating] > position_error, 1, 0)
            dxu[1, rotating] = 2 * error[rotating]
        if in_approach_state is not None:
            return dxu, approach
        return dxu

    return controller_hybrid


def _parked(states, poses, position_error, rotation_error):
    near = np.linalg.norm(states[:2, :] - poses[:2, :], axis=0) < position_error
    turned = np.abs(wrap_angle(states[2, :] - poses[2, :])) < rotation_error
    return near & turned


def create_pose_parking_controller_clf(approach_angle_gain=1, desired_angle_gain=2.7,
                                       rotation_error_gain=1, wheel_velocity_limit=10.0,
                                       wheel_radius=0.016, base_length=0.105,
                                       position_error=0.05, rotation_error=0.2):
    """create_pose_controller_clf whose command is zero for robots already within
    position_error and rotation_error of their goal."""
    clf = create_pose_controller_clf(approach_angle_gain, desired_angle_gain,
                                     rotation_error_gain, wheel_velocity_limit, wheel_radius,
                                     base_length)

    def controller_clf_parking(states, poses):
        dxu = clf(states, poses)
        dxu[:, _parked(states, poses, position_error, rotation_error)] = 0
        return dxu

    return controller_clf_parking


def create_pose_parking_controller_hybrid(linear_velocity_gain=0.8,
                                          angular_velocity_limit=np.pi,
                                          velocity_magnitude_limit=0.15, position_error=0.05,
                                          position_epsilon=0.01, rotation_error=0.2):
    """create_pose_controller_hybrid whose command is zero for robots already within
    position_error and rotation_error of their goal."""
    hybrid = create_pose_controller_hybrid(linear_velocity_gain, angular_velocity_limit,
                                           velocity_magnitude_limit, position_error,
                                           position_epsilon, rotation_error)

    def controller_hybrid_parking(states, poses):
        dxu = hybrid(states, poses)
        dxu[:, _parked(states, poses, position_error, rotation_error)] = 0
        return dxu

    return controller_hybrid_parking
