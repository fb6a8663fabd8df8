"""The classic simulator's base class (rps.robotarium_abc.RobotariumABC): constants in lower
case, the argument checks, thresholding, validation and the figure."""

import math  # noqa: F401 (upstream's star import provides math)
import time  # noqa: F401 (and time)
from abc import ABC, abstractmethod

import matplotlib.patches as patches
import matplotlib.pyplot as plt
import numpy as np

import endure.rps_v1.utilities.misc as misc

# Upstream's _validate(errors={}) default is one dictionary shared by every instance.
_SHARED_ERRORS = {}


class RobotariumABC(ABC):
    def __init__(self, number_of_robots=-1, show_figure=True, sim_in_real_time=True,
                 initial_conditions=np.array([])):
        for value, kind, what in (
                (number_of_robots, int, "The number of robots used argument (number_of_robots)"),
                (initial_conditions, np.ndarray,
                 "The initial conditions array argument (initial_conditions)"),
                (show_figure, bool, "The display figure window argument (show_figure)"),
                (sim_in_real_time, bool, "The simulation running at 0.033s per loop "
                                         "(sim_real_time)")):
            assert isinstance(value, kind), (f"{what} provided to create the Robotarium object "
                                             f"must be of type {kind.__name__}. Received type "
                                             f"{type(value).__name__}.")
        assert 0 <= number_of_robots <= 50, (f"Requested {number_of_robots!r} robots to be used "
                                             f"when creating the Robotarium object. The deployed "
                                             f"number of robots must be between 0 and 50.")
        if initial_conditions.size > 0:
            assert initial_conditions.shape == (3, number_of_robots), (
                f"Initial conditions provided when creating the Robotarium object must of size "
                f"3xN, where N is the number of robots used. Expected a 3 x {number_of_robots!r} "
                f"array but received a {initial_conditions.shape[0]!r} x "
                f"{initial_conditions.shape[1]!r} array.")

        self.number_of_robots = number_of_robots
        self.show_figure = show_figure
        self.initial_conditions = initial_conditions
        self.boundaries = [-1.6, -1, 3.2, 2]  # lower-left x, y, width, height
        self.file_path = None
        self.current_file_size = 0

        self.time_step = 0.033
        self.robot_diameter = 0.11
        self.wheel_radius = 0.016
        self.base_length = 0.105
        self.max_linear_velocity = 0.2
        self.max_angular_velocity = 2 * (self.wheel_radius / self.robot_diameter) * (
            self.max_linear_velocity / self.wheel_radius)
        self.max_wheel_velocity = self.max_linear_velocity / self.wheel_radius
        self.robot_radius = self.robot_diameter / 2
        self.robot_length = 0.095
        self.robot_width = 0.09
        self.collision_offset = 0.025
        self.collision_diameter = 0.135

        self.velocities = np.zeros((2, number_of_robots))
        self.poses = self.initial_conditions
        if self.initial_conditions.size == 0:
            self.poses = misc.generate_initial_conditions(self.number_of_robots, spacing=0.2,
                                                          width=2.5, height=1.5)
        self.left_led_commands = []
        self.right_led_commands = []

        self.left_led_patches = []
        self.right_led_patches = []
        self.chassis_patches = []
        self.right_wheel_patches = []
        self.left_wheel_patches = []
        self.base_patches = []
        self.figure, self.axes = plt.subplots()
        if self.show_figure:
            self.axes.set_axis_off()
            for i in range(number_of_robots):
                parts = self._robot_parts(self.poses[:, i])
                chassis = patches.Rectangle(parts["chassis"], self.robot_length, self.robot_width,
                                            angle=parts["angle"], facecolor="#FFD700",
                                            edgecolor="k")
                right_led = patches.Circle(parts["right_led"], self.robot_length / 2 / 5,
                                           fill=False)
                left_led = patches.Circle(parts["left_led"], self.robot_length / 2 / 5,
                                          fill=False)
                right_wheel = patches.Circle(parts["right_wheel"], 0.02, facecolor="k")
                left_wheel = patches.Circle(parts["left_wheel"], 0.02, facecolor="k")
                self.chassis_patches.append(chassis)
                self.left_led_patches.append(left_led)
                self.right_led_patches.append(right_led)
                self.right_wheel_patches.append(right_wheel)
                self.left_wheel_patches.append(left_wheel)
                for patch in (right_wheel, left_wheel, chassis, left_led, right_led):
                    self.axes.add_patch(patch)
            self.boundary_patch = self.axes.add_patch(
                patches.Rectangle(self.boundaries[:2], self.boundaries[2], self.boundaries[3],
                                  fill=False))
            self.axes.set_xlim(self.boundaries[0] - 0.1,
                               self.boundaries[0] + self.boundaries[2] + 0.1)
            self.axes.set_ylim(self.boundaries[1] - 0.1,
                               self.boundaries[1] + self.boundaries[3] + 0.1)
            plt.ion()
            plt.show()
            plt.subplots_adjust(left=-0.03, right=1.03, bottom=-0.03, top=1.03, wspace=0,
                                hspace=0)
        else:
            self.figure.set_visible(False)
            plt.draw()

    def _robot_parts(self, pose):
        """Where the drawing's parts go for one pose: the chassis rectangle's corner and angle
        (degrees), and the centres of the wheels and LEDs."""
        x, y, th = pose
        c, s = np.cos(th), np.sin(th)
        half_l, half_w = self.robot_length / 2, self.robot_width / 2
        centre = np.array([x, y]) + 0.5 * half_l * np.array([c, s])
        forward, left = np.array([c, s]), np.array([-s, c])
        return {"chassis": centre - half_l * forward - half_w * left,
                "angle": th * 180 / np.pi,
                "right_wheel": centre - (half_w + 0.005) * left,
                "left_wheel": centre + (half_w + 0.005) * left,
                "right_led": centre + 0.75 * half_l * forward - 0.025 * left,
                "left_led": centre + 0.75 * half_l * forward + 0.025 * left}

    def _draw(self):
        for i in range(self.number_of_robots):
            parts = self._robot_parts(self.poses[:, i])
            self.chassis_patches[i].xy = parts["chassis"]
            self.chassis_patches[i].angle = parts["angle"]
            self.right_wheel_patches[i].center = parts["right_wheel"]
            self.left_wheel_patches[i].center = parts["left_wheel"]
            self.right_led_patches[i].center = parts["right_led"]
            self.left_led_patches[i].center = parts["left_led"]
            for patch in (self.chassis_patches[i], self.right_wheel_patches[i],
                          self.left_wheel_patches[i], self.right_led_patches[i],
                          self.left_led_patches[i]):
                patch.zorder = 2
        self.figure.canvas.draw_idle()
        self.figure.canvas.flush_events()

    def set_velocities(self, ids, velocities):
        """Stores the 2 x N commands; as upstream, `ids` is ignored and the array is kept by
        reference."""
        self.velocities = velocities

    @abstractmethod
    def get_poses(self):
        raise NotImplementedError()

    @abstractmethod
    def step(self):
        raise NotImplementedError()

    # The rules step() applies (it runs them in C++); kept for scripts that call them.
    def _threshold(self, dxu):
        wheels = self._uni_to_diff(dxu)
        over = np.absolute(wheels) > self.max_wheel_velocity
        wheels[over] = self.max_wheel_velocity * np.sign(wheels[over])
        return self._diff_to_uni(wheels)

    def _uni_to_diff(self, dxu):
        r, l = self.wheel_radius, self.base_length
        return np.vstack((1 / (2 * r) * (2 * dxu[0, :] - l * dxu[1, :]),
                          1 / (2 * r) * (2 * dxu[0, :] + l * dxu[1, :])))

    def _diff_to_uni(self, dxdd):
        r, l = self.wheel_radius, self.base_length
        return np.vstack((r / 2 * (dxdd[0, :] + dxdd[1, :]), r / l * (dxdd[1, :] - dxdd[0, :])))

    def _validate(self, errors=_SHARED_ERRORS):
        """Adds this step's counts to `errors`: per robot outside the arena, per robot of each
        colliding pair, and steps with a wheel command over the limit."""
        p, b = self.poses, self.boundaries
        outside = (p[0, :] < b[0]) | (p[0, :] > b[0] + b[2]) | (p[1, :] < b[1]) | \
            (p[1, :] > b[1] + b[3])
        centres = p[:2, :] + self.collision_offset * np.vstack([np.cos(p[2, :]),
                                                                np.sin(p[2, :])])
        pairs = [(j, k) for j in range(self.number_of_robots - 1)
                 for k in range(j + 1, self.number_of_robots)
                 if np.linalg.norm(centres[:, j] - centres[:, k]) <= self.collision_diameter]
        actuator = bool(np.any(np.absolute(self._uni_to_diff(self.velocities)) >
                               self.max_wheel_velocity))
        return _add_errors(errors, np.flatnonzero(outside), pairs, actuator)


def _add_errors(errors, outside, pairs, actuator):
    """Upstream's error dictionary: {"boundary": {robot: steps}, "collision": {robot: steps},
    "actuator": steps} with a "<kind>_string" describing each."""
    for i in outside:
        boundary = errors.setdefault("boundary", {})
        errors.setdefault("boundary_string", "iteration(s) robots were outside the boundaries.")
        boundary[int(i)] = boundary.get(int(i), 0) + 1
    for j, k in pairs:
        collision = errors.setdefault("collision", {})
        errors.setdefault("collision_string", "iteration(s) where robots collided.")
        for robot in (int(j), int(k)):
            collision[robot] = collision.get(robot, 0) + 1
    if actuator:
        if "actuator" in errors:
            errors["actuator"] += 1
        else:
            errors["actuator"] = 1
            errors["actuator_string"] = (
                "iteration(s) where the actuator limits of at least one robot were exceeded and "
                "thresholded to their maximum rotational velocity.")
    return errors
