"""Pieces the two Robotarium drop-ins (endure.rps and endure.rps_v1) share."""
import numpy as np


def wrap_angle(a):
    """Angles wrapped to (-pi, pi]."""
    return np.arctan2(np.sin(a), np.cos(a))


def goal_frame_errors(states, poses):
    """The control-Lyapunov pose law's errors, per column, in each goal pose's frame: the distance
    rho to the goal, the goal-frame bearing theta and the heading error alpha (wrapped)."""
    c = np.cos(-poses[2, :])
    s = np.sin(-poses[2, :])
    ex = poses[0, :] - states[0, :]
    ey = poses[1, :] - states[1, :]
    gx = c * ex + -s * ey
    gy = s * ex + c * ey
    rho = np.sqrt(gx * gx + gy * gy)
    theta = np.arctan2(gy, gx)
    alpha = wrap_angle(theta - (states[2, :] - poses[2, :]))
    return rho, theta, alpha
