"""The simulator's base class (rps.robotarium_abc.ARobotarium, V2): the GTernal robot's constants,
state arrays, sensor getters, the thresholding and validation rules, and the figure."""

import math
from abc import ABC, abstractmethod

import matplotlib.patches as patches
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D
from numpy.typing import NDArray

from endure.rps.patch_creation.gternal_patch import GTERNALRobotPatch, gternal_patch


class ARobotarium(ABC):
    """Constants (upper case, as upstream), the per-robot state and the drawing."""

    TIME_STEP = 0.033
    MAX_LINEAR_VELOCITY = 0.2
    ROBOT_DIAMETER = 0.11
    WHEEL_RADIUS = 0.016
    BASE_LENGTH = 0.11
    COLLISION_DIAMETER = 0.135
    COLLISION_OFFSET = 0.025
    BOUNDARIES = np.array([-1.6, 1.6, -1.0, 1.0])
    CENTER_OFFSET = 0.01

    DISTANCE_SENSOR_ERROR = 0.03
    DISTANCE_SENSOR_DROPOUT_PROB = 0.035
    DISTANCE_SENSOR_OUTLIER_PROB = 0.014
    DISTANCE_SENSOR_RANGE = 1.2
    # Body-frame x, y (m) and heading (rad) of the seven ToF sensors.
    DISTANCE_SENSORS_ORIENTATION = np.array([
        [-0.04, 0.0, 0.04, 0.05, 0.04, 0.0, -0.04],
        [0.04, 0.06, 0.05, 0.0, -0.05, -0.06, -0.04],
        [math.pi, math.pi / 2, math.pi / 4, 0.0, -math.pi / 4, -math.pi / 2, -math.pi],
    ])

    ENCODER_COUNTS_PER_REVOLUTION = 28
    MOTOR_GEAR_RATIO = 100.37
    IMU_ORIENTATION = np.array([0.0594 - 0.00319, 0.0344628 - 0.0475, 0.0])

    ENCODER_NOISE_STD = 0.25
    ACCELEROMETER_NOISE_STDS = np.array([0.012929, 0.012127, 0.052979])
    GYRO_NOISE_STDS = np.array([0.001663, 0.001216, 0.002372])
    MAGNETOMETER_NOISE_STDS = np.array([3.275843, 2.365798, 5.232685])
    MAGNETOMETER_Z_AVG = -39.8594
    MAGNETOMETER_XY_AVG = 6.0712
    ORIENTATION_NOISE_STD = 0.310830

    MAX_WHEEL_VELOCITY = MAX_LINEAR_VELOCITY / WHEEL_RADIUS
    MAX_ANGULAR_VELOCITY = 2.0 * (WHEEL_RADIUS / ROBOT_DIAMETER) * (MAX_LINEAR_VELOCITY /
                                                                    WHEEL_RADIUS)

    def __init__(self, **kwargs):
        n = kwargs.get("number_of_robots", 0)
        initial_conditions = kwargs.get("initial_conditions", np.array([]))
        self.show_obstacles = kwargs.get("show_obstacles", True)
        self.show_arena_boundaries = kwargs.get("show_arena_boundaries", True)
        self.show_robot_patches = kwargs.get("show_robot_patches", True)
        self.show_distance_endpoints = kwargs.get("show_distance_endpoints", True)
        self.show_distance_rays = kwargs.get("show_distance_rays", False)
        assert 0 <= n <= 50, "Number of robots must be >= 0 and <= 50"

        self.number_of_robots = n
        self.show_figure = kwargs.get("show_figure", False)
        self._velocities = np.zeros((2, n))
        self._velocities_old = np.zeros((2, n))
        if initial_conditions.size > 0:
            self._poses = np.array(initial_conditions, dtype=float, order="C", copy=True)
        else:
            self._poses = np.zeros((3, n))
        self._distances = np.full((7, n), np.nan)
        self._accelerations = np.zeros((3, n))
        self._orientations = np.zeros(n)
        self._magnetic_fields = np.zeros((3, n))
        self._gyros = np.zeros((3, n))
        self._initial_encoders = np.zeros((2, n))
        self._encoders = np.zeros((2, n))
        self._leds = np.zeros((3, n))
        self._distance_sensors_enabled = kwargs.get("use_distance_sensors", False)
        if self._distance_sensors_enabled:
            self._distance_endpoints = np.full((2, 7, n), np.nan)
        self._cm = plt.get_cmap("tab20")
        self.obstacles = kwargs.get("obstacles", None)
        if self.show_figure:
            self._initialize_visualization()
        self.initializing = True

    @abstractmethod
    def get_poses(self) -> NDArray[np.floating]:
        pass

    @abstractmethod
    def initialize(self, initial_conditions: NDArray[np.floating]):
        pass

    @abstractmethod
    def step(self):
        pass

    @abstractmethod
    def debug(self):
        pass

    def set_velocities(self, ids, velocities):
        """Commands (v, omega) for the robots `ids` (columns of velocities)."""
        assert velocities.shape[1] <= self.number_of_robots, (
            f"Column count of velocities ({velocities.shape[1]}) must be <= number_of_robots "
            f"({self.number_of_robots})")
        self._velocities[:, ids] = velocities

    def robot_colormap(self):
        return self._cm

    def get_distances(self):
        return self._distances.copy()

    def get_distance_endpoints(self):
        return self._distance_endpoints.copy()

    def get_accelerations(self):
        return self._accelerations.copy()

    def get_orientations(self):
        return self._orientations.copy()

    def get_magnetic_fields(self):
        return self._magnetic_fields.copy()

    def get_gyros(self):
        return self._gyros.copy()

    def get_encoders(self):
        return np.int32(self._encoders) - np.int32(self._initial_encoders)

    # The rules step() applies (it runs them in C++); kept for scripts that call them.
    def _threshold(self, dxu):
        wheels = self._uni_to_diff(dxu)
        over = np.abs(wheels) > self.MAX_WHEEL_VELOCITY
        wheels[over] = self.MAX_WHEEL_VELOCITY * np.sign(wheels[over])
        return self._diff_to_uni(wheels)

    def _uni_to_diff(self, dxu):
        r, l = self.WHEEL_RADIUS, self.BASE_LENGTH
        return np.vstack([(1 / (2 * r)) * (2 * dxu[0, :] - l * dxu[1, :]),
                          (1 / (2 * r)) * (2 * dxu[0, :] + l * dxu[1, :])])

    def _diff_to_uni(self, dxdd):
        r, l = self.WHEEL_RADIUS, self.BASE_LENGTH
        return np.vstack([(r / 2) * (dxdd[0, :] + dxdd[1, :]),
                          (r / l) * (dxdd[1, :] - dxdd[0, :])])

    def _validate(self, errors: dict) -> dict:
        """Adds this step's counts: any robot outside BOUNDARIES, each pair of collision circles
        within COLLISION_DIAMETER, any wheel command over the limit (not while initialising)."""
        if self.initializing:
            return errors
        p, b = self._poses, self.BOUNDARIES
        x, y = p[0, :], p[1, :]
        if np.any((x < b[0]) | (x > b[1]) | (y < b[2]) | (y > b[3])):
            errors["robots_outside_boundaries"] = errors.get("robots_outside_boundaries", 0) + 1
        centres = p[:2, :] + self.COLLISION_OFFSET * np.vstack([np.cos(p[2, :]), np.sin(p[2, :])])
        n = self.number_of_robots
        for i in range(n - 1):
            gaps = np.linalg.norm(centres[:, i + 1:] - centres[:, i:i + 1], axis=0)
            close = int(np.count_nonzero(gaps <= self.COLLISION_DIAMETER))
            if close:
                errors["robots_too_close"] = errors.get("robots_too_close", 0) + close
        if np.any(np.abs(self._uni_to_diff(self._velocities)) > self.MAX_WHEEL_VELOCITY):
            errors["exceeded_actuator_limits"] = errors.get("exceeded_actuator_limits", 0) + 1
        return errors

    # ---- Figure --------------------------------------------------------------------------------

    def _initialize_visualization(self) -> None:
        pad = 0.05
        b = self.BOUNDARIES
        scale = 2.5
        self._fig, self._axes_handle = plt.subplots(
            figsize=((b[1] - b[0] + 2 * pad) * scale, (b[3] - b[2] + 2 * pad) * scale))
        ax = self._axes_handle
        ax.set_aspect("equal")
        ax.set_xlim([b[0] - pad, b[1] + pad])
        ax.set_ylim([b[2] - pad, b[3] + pad])
        ax.axis("off")
        if self.show_arena_boundaries:
            ax.add_patch(patches.Rectangle((b[0], b[2]), b[1] - b[0], b[3] - b[2], linewidth=2,
                                           edgecolor="k", facecolor="none"))
        shared = gternal_patch()
        self._robot_handle = []
        if self.show_robot_patches:
            self._robot_handle = [GTERNALRobotPatch(axes=ax, pose=self._poses[:, i],
                                                    patch_data=shared)
                                  for i in range(self.number_of_robots)]
        if self._distance_sensors_enabled and self.show_distance_endpoints:
            self._distance_endpoint_patches = [
                ax.scatter(np.full(7, np.nan), np.full(7, np.nan), s=50, color=self._cm(i % 20),
                           zorder=3, label=f"Robot {i} Sensors")
                for i in range(self.number_of_robots)]
        if self._distance_sensors_enabled and self.show_distance_rays:
            self._distance_ray_lines = []
            for i in range(self.number_of_robots):
                lines = []
                for _ in range(7):
                    line = Line2D([self._poses[0, i]] * 2, [self._poses[1, i]] * 2,
                                  linewidth=0.5, color=self._cm(i % 20), zorder=2)
                    ax.add_line(line)
                    lines.append(line)
                self._distance_ray_lines.append(lines)
        if self.show_obstacles and self.obstacles is not None:
            for segment in self.obstacles:
                ax.add_line(Line2D([segment[0, 0], segment[1, 0]], [segment[0, 1], segment[1, 1]],
                                   linewidth=4, color="0.5"))
        plt.ion()
        plt.show()
        plt.subplots_adjust(left=0.01, right=0.99, bottom=0.01, top=0.99)

    def _draw_robots(self) -> None:
        if self.show_robot_patches:
            for i, handle in enumerate(self._robot_handle):
                handle.set_pose(self._poses[:, i])
                handle.set_led(self._leds[:, i])
                handle.set_zorder(2)
        if self.show_figure:
            self._fig.canvas.draw_idle()
            self._fig.canvas.flush_events()

    def _sensor_starts(self):
        """2 x 7 x N world positions of every robot's sensors."""
        th = self._poses[2, :]
        c, s = np.cos(th), np.sin(th)
        ox = self.DISTANCE_SENSORS_ORIENTATION[0, :, None]
        oy = self.DISTANCE_SENSORS_ORIENTATION[1, :, None]
        return np.stack([c * ox - s * oy + self._poses[0, :], s * ox + c * oy + self._poses[1, :]])

    def _calculate_endpoints(self, distances):
        """2 x 7 x N points where each sensor's reading ends (NaN where it reads nothing)."""
        starts = self._sensor_starts()
        angles = self._poses[2, :] + self.DISTANCE_SENSORS_ORIENTATION[2, :, None]
        ends = starts + distances * np.stack([np.cos(angles), np.sin(angles)])
        return np.where(distances >= 0, ends, np.nan)

    def _draw_distance_rays(self, endpoints):
        starts = self._sensor_starts()
        for i, lines in enumerate(self._distance_ray_lines):
            for j, line in enumerate(lines):
                line.set_data([starts[0, j, i], endpoints[0, j, i]],
                              [starts[1, j, i], endpoints[1, j, i]])

    def _draw_distance_endpoints(self, endpoints):
        for i, scatter in enumerate(self._distance_endpoint_patches):
            scatter.set_offsets(endpoints[:, :, i].T)
