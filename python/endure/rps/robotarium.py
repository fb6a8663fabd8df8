"""The simulator (rps.robotarium.Robotarium, V2) with endure's C++ step.

Construction draws the charger slots (Python's random.sample), then, without initial
conditions, random poses (numpy), then drives the robots from the chargers to the initial
conditions as the Robotarium does before an experiment, unless skip_initialization. Every
step() draws 12 N standard normals from numpy's global state for the encoder, IMU and compass
models, after any distance-sensor draws, so a seeded script sees upstream's random sequence.
"""

import time

import numpy as np

from endure._endure import rps as _kernels
from endure.rps.robotarium_abc import ARobotarium
from endure.rps.utilities.barrier_certificates import create_uni_barrier_certificate
from endure.rps.utilities.controllers import create_pose_controller_hybrid
from endure.rps.utilities.misc import create_at_pose, determine_font_size, \
    generate_initial_poses, generate_random_poses
from endure.rps.utilities.sensors import simulate_distance_sensors

# Drive-on phase: a robot that moved less than this (m) in this many steps is deadlocked and
# gets a random waypoint.
_DEADLOCK_STEPS = 5 * 30
_DEADLOCK_EPSILON_M = 0.1


class Robotarium(ARobotarium):
    """Robotarium(number_of_robots, show_figure=False, initial_conditions=np.array([]),
    use_distance_sensors=False, obstacles=None, sim_in_real_time=True,
    skip_initialization=False, show_arena_boundaries=True, show_robot_patches=True,
    show_distance_endpoints=True, show_distance_rays=False, show_obstacles=True).

    Alternate get_poses() (a copy of the 3 x N poses) and step(); set_velocities(ids, dxu) in
    between. debug() prints the report the Robotarium's verifier gives."""

    def __init__(self, **kwargs):
        n = kwargs.get("number_of_robots", -1)
        show_figure = kwargs.get("show_figure", False)
        initial_conditions = kwargs.get("initial_conditions", np.array([]))
        use_distance_sensors = kwargs.get("use_distance_sensors", False)
        sim_in_real_time = kwargs.get("sim_in_real_time", True)
        skip_initialization = kwargs.get("skip_initialization", False)
        for value, kind, name in ((n, int, "NumberOfRobots"), (show_figure, bool, "ShowFigure"),
                                  (sim_in_real_time, bool, "SimInRealTime"),
                                  (use_distance_sensors, bool, "UseDistanceSensors")):
            assert isinstance(value, kind), (f"{name} must be {'an integer' if kind is int else 'a boolean'}."
                                             f" Received type {type(value).__name__}.")
        assert isinstance(initial_conditions, np.ndarray), (
            f"InitialConditions must be a numpy ndarray. Received type "
            f"{type(initial_conditions).__name__}.")

        b, d = ARobotarium.BOUNDARIES, ARobotarium.ROBOT_DIAMETER
        chargers = generate_initial_poses(n, width=b[1] - b[0] - d, height=b[3] - b[2] - d)
        if initial_conditions.size == 0:
            initial_conditions = generate_random_poses(n, spacing=0.5, width=2.75, height=1.75)

        super().__init__(
            number_of_robots=n, show_figure=show_figure, initial_conditions=chargers,
            use_distance_sensors=use_distance_sensors, obstacles=kwargs.get("obstacles", None),
            **{key: kwargs.get(key, default) for key, default in (
                ("show_arena_boundaries", True), ("show_robot_patches", True),
                ("show_distance_endpoints", True), ("show_distance_rays", False),
                ("show_obstacles", True))})

        self._sim_in_real_time = sim_in_real_time
        self._previous_render_time = time.time()
        self._called_step_already = True
        self._checked_poses_already = False
        self._errors = {}
        self._iteration = 0

        if skip_initialization:
            self._poses = np.array(initial_conditions, dtype=float, order="C", copy=True)
        else:
            self.initialize(initial_conditions)
        self.initializing = False

    def initialize(self, initial_conditions):
        """Drives the robots from their chargers to initial_conditions: the hybrid pose
        controller under the unicycle barrier, with random waypoints for deadlocked robots,
        until every robot is within 0.05 m and 0.2 rad."""
        n = self.number_of_robots
        print(f"Initializing {n} robots to initial conditions...")
        label = None
        if self.show_figure:
            label = self._axes_handle.text(
                0, -0.5, "...INITIALIZING...", fontsize=determine_font_size(self, 0.1),
                color="b", fontweight="bold", horizontalalignment="center",
                verticalalignment="center", zorder=999)

        barrier = create_uni_barrier_certificate()
        controller = create_pose_controller_hybrid(angular_velocity_limit=np.pi / 3.0,
                                                   position_epsilon=0.03, position_error=0.05,
                                                   rotation_error=0.1)
        at_pose = create_at_pose(position_error=0.05, rotation_error=0.2)
        b = self.BOUNDARIES

        def random_waypoint(p):
            # Uniform within 0.25 m of p, clipped to the arena (its bounds come in as low > high).
            return np.array([
                np.random.uniform(low=min(p[0] + 0.25, b[1]), high=max(p[0] - 0.25, b[0])),
                np.random.uniform(low=min(p[1] + 0.25, b[3]), high=max(p[1] - 0.25, b[2])),
                np.random.uniform(low=-np.pi, high=np.pi)])

        x = self.get_poses()
        count = 0
        timers = np.zeros(n, dtype=int)
        anchors = x.copy()
        waypointing = np.zeros(n, dtype=bool)
        waypoints = generate_random_poses(n, spacing=0.4, width=2.75, height=1.75)
        ids = np.arange(n)

        self.step()
        while not at_pose(x, initial_conditions)[0]:
            x = self.get_poses()
            dxu = controller(x, initial_conditions)
            arrived = at_pose(x, initial_conditions)[1]
            # Upstream selects the robots to supervise with np.isin(ids, arrived), a test on
            # the mask's values (0 and 1), not its positions; the same robots are chosen here.
            for i in ids[~np.isin(ids, arrived)]:
                moved = np.linalg.norm(anchors[:2, i] - x[:2, i])
                if waypointing[i]:
                    dxu[:, i] = controller(x[:, i:i + 1], waypoints[:, i:i + 1])[:, 0]
                    if moved > _DEADLOCK_EPSILON_M:
                        waypointing[i] = False
                    elif count - timers[i] > _DEADLOCK_STEPS:
                        waypoints[:, i] = random_waypoint(x[:, i])
                        timers[i] = count
                elif count - timers[i] > _DEADLOCK_STEPS and moved < _DEADLOCK_EPSILON_M:
                    waypointing[i] = True
                    waypoints[:, i] = random_waypoint(x[:, i])
                    timers[i] = count
                elif moved > _DEADLOCK_EPSILON_M or np.linalg.norm(
                        controller(x[:, i:i + 1], initial_conditions[:, i:i + 1])[:, 0]) <= 0.1:
                    timers[i] = count
                    anchors[:, i] = x[:, i]
            count += 1
            self.set_velocities(ids, barrier(dxu, x))
            self.step()

        print("At initial conditions... Starting Experiment")
        if label is not None:
            label.remove()

    def get_poses(self):
        """A copy of the 3 x N poses (x, y, theta). Once per step()."""
        assert not self._checked_poses_already, "Can only call get_poses() once per call of step()!"
        self._called_step_already = False
        self._checked_poses_already = True
        return self._poses.copy()

    def step(self):
        """Validates (outside the drive-on phase), thresholds the commands to the wheel limits,
        integrates the unicycles for TIME_STEP, simulates the sensors, draws, and waits for real
        time if asked to."""
        assert not self._called_step_already, "Make sure you call get_poses before calling step()!"
        self._called_step_already = True
        self._checked_poses_already = False

        n = self.number_of_robots
        if self._distance_sensors_enabled:
            outside, close, actuator = _kernels.step_v2(self._poses, self._velocities,
                                                        self._velocities_old, not self.initializing)
        else:
            # No draws come between the step and the sensor models: one call for both.
            outside, close, actuator = _kernels.step_sensors_v2(
                self._poses, self._velocities, self._velocities_old, not self.initializing,
                np.random.standard_normal(12 * n), self._encoders, self._accelerations,
                self._gyros, self._magnetic_fields, self._orientations)
        if outside or close or actuator:
            errors = self._errors
            if outside:
                errors["robots_outside_boundaries"] = errors.get("robots_outside_boundaries", 0) + 1
            if close:
                errors["robots_too_close"] = errors.get("robots_too_close", 0) + close
            if actuator:
                errors["exceeded_actuator_limits"] = errors.get("exceeded_actuator_limits", 0) + 1
        self._iteration += 1

        if self._distance_sensors_enabled:
            self._distances = simulate_distance_sensors(
                poses=self._poses, obstacles=self.obstacles,
                distance_sensors_orientation=self.DISTANCE_SENSORS_ORIENTATION,
                robot_diameter=self.ROBOT_DIAMETER, robot_center_offset=self.CENTER_OFFSET,
                distance_sensor_range=self.DISTANCE_SENSOR_RANGE,
                distance_sensor_error=self.DISTANCE_SENSOR_ERROR,
                distance_sensor_dropout_prob=self.DISTANCE_SENSOR_DROPOUT_PROB,
                distance_sensor_outlier_prob=self.DISTANCE_SENSOR_OUTLIER_PROB)
            self._distance_endpoints = self._calculate_endpoints(self._distances)
            _kernels.sensors_v2(self._poses, self._velocities, self._velocities_old,
                                np.random.standard_normal(12 * n), self._encoders,
                                self._accelerations, self._gyros, self._magnetic_fields,
                                self._orientations)

        if self.show_figure:
            self._draw_robots()
            if not self.initializing and self._distance_sensors_enabled:
                if self.show_distance_endpoints:
                    self._draw_distance_endpoints(self._distance_endpoints)
                if self.show_distance_rays:
                    self._draw_distance_rays(self._distance_endpoints)

        if self._sim_in_real_time:
            while time.time() - self._previous_render_time < self.TIME_STEP:
                pass
            self._previous_render_time = time.time()

    # The sensor models step() runs in C++, one reading set at a time, for scripts that call them.
    def simulate_encoder_readings(self):
        noise = np.random.standard_normal((2, self.number_of_robots))
        delta = (self._uni_to_diff(self._velocities) * self.TIME_STEP *
                 self.ENCODER_COUNTS_PER_REVOLUTION * self.MOTOR_GEAR_RATIO / (2 * np.pi))
        delta += self.ENCODER_NOISE_STD * np.sqrt(np.maximum(np.abs(delta), 1.0)) * noise
        self._encoders += np.round(delta)

    def simulate_accelerations(self):
        v, v_old, imu = self._velocities, self._velocities_old, self.IMU_ORIENTATION
        linear = (v[0, :] - v_old[0, :]) / self.TIME_STEP
        angular = (v[1, :] - v_old[1, :]) / self.TIME_STEP
        zero = np.zeros_like(linear)
        w2 = np.square(v[1, :])
        body = (np.vstack([linear, zero, zero]) + np.vstack([-angular * imu[1], angular * imu[0], zero])
                + np.vstack([-w2 * imu[0], -w2 * imu[1], zero])
                + np.vstack([zero, zero, -9.81 * np.ones_like(linear)]))
        self._accelerations = body + self.ACCELEROMETER_NOISE_STDS.reshape(3, 1) * \
            np.random.standard_normal((3, self.number_of_robots))

    def simulate_gyros(self):
        zero = np.zeros(self.number_of_robots)
        self._gyros = np.vstack([zero, zero, self._velocities[1, :]]) + \
            self.GYRO_NOISE_STDS.reshape(3, 1) * np.random.standard_normal((3, self.number_of_robots))

    def simulate_magnetometers(self):
        th = self._poses[2, :]
        field = np.vstack([self.MAGNETOMETER_XY_AVG * np.cos(th), -self.MAGNETOMETER_XY_AVG * np.sin(th),
                           self.MAGNETOMETER_Z_AVG * np.ones_like(th)])
        self._magnetic_fields = field + self.MAGNETOMETER_NOISE_STDS.reshape(3, 1) * \
            np.random.standard_normal((3, self.number_of_robots))

    def simulate_orientations(self):
        degrees = self._poses[2, :] * (180.0 / np.pi)
        noise = self.ORIENTATION_NOISE_STD * np.random.standard_normal(self.number_of_robots)
        self._orientations = np.mod(degrees + noise, 360.0)

    def debug(self):
        """Prints the run time the experiment would take and the verifier's verdict: collisions
        and boundary exits are errors, actuator saturation a warning."""
        print(f"Your simulation took approximately {self._iteration * self.TIME_STEP:.2f} real "
              f"seconds to execute.\n")
        too_close = self._errors.get("robots_too_close", 0)
        outside = self._errors.get("robots_outside_boundaries", 0)
        actuator = self._errors.get("exceeded_actuator_limits", 0)
        if too_close + outside == 0 and actuator == 0:
            print("No errors or warnings in your simulation!  Your script will run on the "
                  "Robotarium!\n")
        elif too_close + outside == 0:
            print("No hard errors detected, your script will run on the Robotarium!\n")
            print(f"WARNING: {actuator} out of {self._iteration} "
                  f"(~{100 * actuator / max(self._iteration, 1):.0f}%) timesteps had velocity "
                  f"command(s) exceed actuator limits.\n"
                  f"         A large percentage of exceeded actuator commands will cause "
                  f"noticeable\n"
                  f"         differences between this simulation and the physical Robotarium.")
        else:
            print("Errors detected, your script will NOT run on the Robotarium!\n")
            print("Errors:")
            if too_close:
                print(f"\t Simulation had {too_close} time steps where robots were too close "
                      f"(potential collision).")
            if outside:
                print(f"\t Simulation had {outside} time steps where robots were outside "
                      f"boundaries.")
            print("\nPlease fix the noted errors in your simulation; otherwise, your experiment "
                  "will be rejected.")
