"""Initial conditions, convergence checks and figure sizing (classic rps.utilities.misc)."""

import matplotlib.pyplot as plt  # noqa: F401 (upstream's star import provides plt)
import numpy as np

from ...rps.utilities.misc import _draw_spaced


def _number(value, name, function, kinds=(float, int)):
    assert isinstance(value, kinds), (f"In the function {function}, {name} must be of type "
                                      f"{' or '.join(k.__name__ for k in kinds)}. Received type "
                                      f"{type(value).__name__}.")


def generate_initial_conditions(N, spacing=0.3, width=3, height=1.8):
    """3 x N poses: positions uniform in a width x height box centred at the origin and at
    least `spacing` apart (at most 200 candidates), then headings uniform in [-pi, pi)."""
    name = "generate_initial_conditions"
    _number(N, "the number of robots (N)", name, (int,))
    for value, what in ((spacing, "the spacing (spacing)"), (width, "the width (width)"),
                        (height, "the height (height)")):
        _number(value, what, name)
    for value, what in ((N, "the number of robots (N)"), (spacing, "the spacing (spacing)"),
                        (width, "the width (width)"), (height, "the height (height)")):
        assert value > 0, f"In the function {name}, {what} must be positive. Received {value!r}."
    most = int((width * height) / (spacing ** 2))
    if N > most:
        raise ValueError(f"In the function {name}, Cannot fit {N} points with spacing {spacing} "
                         f"in a {width}m x {height}m area. Max possible (approx): {most}.")
    points, count = _draw_spaced(N, spacing, width, height, attempts=200)
    if count < N:
        raise RuntimeError("Could not generate enough points with the given spacing. "
                           "Try reducing N or spacing.")
    poses = np.zeros((3, N))
    poses[0:2, :] = points.T
    poses[2, :] = np.random.uniform(-np.pi, np.pi, N)
    return poses


def _check(states, goals, goal_rows, name, same_shape):
    for value, what in ((states, "the robot states (states)"), (goals, "the goals")):
        assert isinstance(value, np.ndarray), (f"In the {name} function, {what} must be a numpy "
                                               f"ndarray. Received type {type(value).__name__}.")
    assert states.shape[0] == 3, (f"In the {name} function, the robot states must have 3 rows. "
                                  f"Received {states.shape[0]}.")
    assert goals.shape[0] == goal_rows, (f"In the {name} function, the goals must have "
                                         f"{goal_rows} rows. Received {goals.shape[0]}.")
    assert (states.shape == goals.shape) if same_shape else states.shape[1] == goals.shape[1], (
        f"In the {name} function, the states and goals must have one column per robot. "
        f"Received a {states.shape[0]} x {states.shape[1]} and a {goals.shape[0]} x "
        f"{goals.shape[1]} array.")


def at_pose(states, poses, position_error=0.05, rotation_error=0.2):
    """np.nonzero of the robots within position_error (m) and rotation_error (rad) of their
    poses: a tuple holding one index array."""
    _number(position_error, "the position error (position_error)", "at_pose")
    _number(rotation_error, "the rotation error (rotation_error)", "at_pose")
    _check(states, poses, 3, "at_pose", True)
    turn = states[2, :] - poses[2, :]
    turn = np.abs(np.arctan2(np.sin(turn), np.cos(turn)))
    dist = np.linalg.norm(states[:2, :] - poses[:2, :], 2, 0)
    return np.nonzero((turn <= rotation_error) & (dist <= position_error))


def at_position(states, points, position_error=0.02):
    """np.nonzero of the robots within position_error (m) of their points."""
    _number(position_error, "the position error (position_error)", "at_position")
    _check(states, points, 2, "at_position", False)
    return np.nonzero(np.linalg.norm(states[:2, :] - points, 2, 0) <= position_error)


def determine_marker_size(robotarium_instance, marker_size_meters):
    """scatter() marker size (points^2) of a marker marker_size_meters across on the figure."""
    r = robotarium_instance
    pixels = r.axes.transData.transform(np.array([[r.boundaries[2]], [r.boundaries[3]]]))
    return (pixels[0, 0] * (marker_size_meters / r.boundaries[2])) ** 2.


def determine_font_size(robotarium_instance, font_height_meters):
    """Font size whose height is font_height_meters on the figure."""
    r = robotarium_instance
    y1, y2 = r.axes.get_window_extent().get_points()[:, 1]
    return ((y2 - y1) / r.boundaries[2]) * font_height_meters
