"""The classic simulator (rps.robotarium.Robotarium) with endure's C++ step.

As upstream: get_poses() returns the live pose array (step() moves it in place; it is the very
initial_conditions array passed in), set_velocities keeps the caller's array, and the error
counts are shared by every instance in the process.
"""

import math
import time

import numpy as np

from endure._endure import rps as _kernels
from endure.rps_v1.robotarium_abc import *  # noqa: F401,F403 (upstream's star import)
from endure.rps_v1.robotarium_abc import RobotariumABC, _SHARED_ERRORS, _add_errors


class Robotarium(RobotariumABC):
    def __init__(self, number_of_robots=-1, show_figure=True, sim_in_real_time=True,
                 initial_conditions=np.array([])):
        super().__init__(number_of_robots, show_figure, sim_in_real_time, initial_conditions)
        self.previous_render_time = time.time()
        self.sim_in_real_time = sim_in_real_time
        self._called_step_already = True
        self._checked_poses_already = False
        self._errors = {}
        self._iterations = 0

    def get_poses(self):
        """The 3 x N poses (the live array). Once per step()."""
        assert not self._checked_poses_already, \
            "Can only call get_poses() once per call of step()."
        self._called_step_already = False
        self._checked_poses_already = True
        return self.poses

    def call_at_scripts_end(self):
        """Prints the run time the experiment would take and the per-robot error counts."""
        print("##### DEBUG OUTPUT #####")
        print(f"Your simulation will take approximately "
              f"{math.ceil(self._iterations * self.time_step)} real seconds when deployed on the "
              f"Robotarium. \n")
        errors = self._errors
        if errors:
            if "boundary" in errors:
                print(f"\t Simulation had {max(errors['boundary'].values())} "
                      f"{errors['boundary_string']}\n")
            if "collision" in errors:
                print(f"\t Simulation had {max(errors['collision'].values())} "
                      f"{errors['collision_string']}\n")
            if "actuator" in errors:
                print(f"\t Simulation had {errors['actuator']} {errors['actuator_string']}")
        else:
            print("No errors in your simulation! Acceptance of your experiment is likely!")

    def step(self):
        """Validates, thresholds the commands to the wheel limits, integrates the unicycles for
        time_step, draws, and waits for real time if asked to."""
        assert not self._called_step_already, \
            "Make sure to call get_poses before calling step() again."
        self._called_step_already = True
        self._checked_poses_already = False

        velocities = np.array(self.velocities, dtype=float, order="C")
        poses = self.poses
        in_place = (isinstance(poses, np.ndarray) and poses.dtype == np.float64 and
                    poses.flags.c_contiguous and poses.flags.writeable)
        if not in_place:
            poses = np.array(self.poses, dtype=float, order="C")
        outside, pairs, actuator = _kernels.step(poses, velocities, False, True)
        if not in_place:
            self.poses[...] = poses
        self._errors = _add_errors(_SHARED_ERRORS, np.flatnonzero(outside), pairs, actuator)
        self._iterations += 1
        self.velocities = velocities

        if self.show_figure:
            self._draw()
        if self.sim_in_real_time:
            t = time.time()
            while t - self.previous_render_time < self.time_step:
                t = time.time()
            self.previous_render_time = t
