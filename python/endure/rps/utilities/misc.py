"""Initial poses, convergence checks and small helpers (rps.utilities.misc, V2).

Random draws come from numpy's global state (np.random.rand) and, for the charger slots of
generate_initial_poses, Python's `random` module, in the reference's order and number, so a
seeded script gets the same poses.
"""

import random
from datetime import datetime

import numpy as np
from numpy.typing import NDArray


def determine_font_size(robotarium_instance, font_height_meters: float) -> float:
    """Font size (points) whose height is font_height_meters on the Robotarium's figure."""
    fig = robotarium_instance._fig
    fig.canvas.draw()
    height_px = fig.get_size_inches()[1] * fig.dpi
    bounds = robotarium_instance.BOUNDARIES
    return height_px * (font_height_meters / (bounds[3] - bounds[2]))


def generate_initial_poses(N: int, width: float = 3.0, height: float = 1.0) -> NDArray[np.floating]:
    """N distinct charger slots, drawn with random.sample: 11 x positions across `width` on the
    bottom (heading +pi/2) and top (heading -pi/2) edges of a width x height box."""
    slots = []
    for x in np.linspace(-width / 2, width / 2, 11, endpoint=True):
        for y in (-height / 2, height / 2):
            slots.append([x, y, np.pi / 2 if y < 0 else -np.pi / 2])
    return np.array(random.sample(slots, N)).T


def _draw_spaced(N, spacing, width, height, attempts):
    """Rejection sampling from numpy's global state, as both rps versions draw: up to `attempts`
    candidates uniform in a width x height box centred at the origin, each kept if at least
    `spacing` from those kept. Returns the (N, 2) buffer and how many were kept."""
    points = np.empty((N, 2))
    count = 0
    for _ in range(attempts):
        if count == N:
            break
        x = (np.random.rand() - 0.5) * width
        y = (np.random.rand() - 0.5) * height
        if count == 0 or np.all(np.sqrt((points[:count, 0] - x) ** 2 +
                                        (points[:count, 1] - y) ** 2) >= spacing):
            points[count] = (x, y)
            count += 1
    return points, count


def _spaced_points(N, spacing, width, height, what):
    assert isinstance(N, int) and N > 0, "N must be a positive integer."
    assert spacing > 0, "spacing must be positive."
    assert width > 0 and height > 0, "width and height must be positive."
    most = int(np.floor((width * height) / (spacing ** 2)))
    assert N <= most, (f"Cannot fit {N} {what} with spacing {spacing:.2f} m into a "
                       f"{width:.2f} x {height:.2f} m area. Approximate maximum: {most}.")
    points, count = _draw_spaced(N, spacing, width, height, attempts=10000)
    assert count == N, (f"Could not place {N} {what} with spacing {spacing:.2f} m after 10000 "
                        f"attempts. Try reducing N or spacing.")
    return points.T


def generate_random_poses(N, spacing=0.5, width=3.0, height=1.8):
    """3 x N poses: positions uniform in a width x height box centred at the origin, at least
    `spacing` apart (rejection sampling, at most 10000 candidates), then headings in [-pi, pi)."""
    points = _spaced_points(N, spacing, width, height, "poses")
    poses = np.zeros((3, N))
    poses[:2, :] = points
    poses[2, :] = np.random.rand(N) * 2 * np.pi - np.pi
    return poses


def generate_random_positions(N, spacing=0.5, width=3.0, height=1.8):
    """2 x N positions drawn as generate_random_poses draws its positions (no headings)."""
    return _spaced_points(N, spacing, width, height, "positions")


def create_at_pose(position_error=0.05, rotation_error=0.2):
    """f(states 3xN, poses 3xN) -> (all arrived, per-robot bool mask): within position_error
    (m) and rotation_error (rad, wrapped)."""

    def check_at_pose(states, poses):
        n = states.shape[1]
        assert states.shape[0] == 3, f"states must be 3xN. Got {states.shape[0]}x{n}."
        assert poses.shape[0] == 3, f"poses must be 3xN. Got {poses.shape[0]}x{poses.shape[1]}."
        assert poses.shape[1] == n, \
            f"states and poses must have the same number of columns ({n} vs {poses.shape[1]})."
        near = np.linalg.norm(states[:2, :] - poses[:2, :], axis=0) <= position_error
        error = states[2, :] - poses[2, :]
        turned = np.abs(np.arctan2(np.sin(error), np.cos(error))) <= rotation_error
        mask = near & turned
        return bool(np.all(mask)), mask

    return check_at_pose


def create_at_position(position_error=0.05):
    """f(states, positions 2xN) -> (all arrived, per-robot bool mask), within position_error."""

    def check_at_position(states, positions):
        n = states.shape[1]
        assert states.shape[0] >= 2, f"states must be at least 2xN. Got {states.shape[0]}x{n}."
        assert positions.shape[0] == 2, \
            f"positions must be 2xN. Got {positions.shape[0]}x{positions.shape[1]}."
        assert positions.shape[1] == n, (f"states and positions must have the same number of "
                                         f"columns ({n} vs {positions.shape[1]}).")
        mask = np.linalg.norm(states[:2, :] - positions[:2, :], axis=0) <= position_error
        return bool(np.all(mask)), mask

    return check_at_position


def rotation_matrix(theta):
    """3 x 3 x N homogeneous 2-D rotations, one per angle of theta."""
    theta = np.atleast_1d(theta).flatten()
    c = np.cos(theta)
    s = np.sin(theta)
    rotations = np.zeros((3, 3, len(theta)))
    rotations[0, 0, :] = c
    rotations[0, 1, :] = -s
    rotations[1, 0, :] = s
    rotations[1, 1, :] = c
    rotations[2, 2, :] = 1.0
    return rotations


def unique_filename(file_name):
    """file_name_YYYY_MM_DD_HH_MM_SS.npy"""
    return f"{file_name}_{datetime.now().strftime('%Y_%m_%d_%H_%M_%S')}.npy"
