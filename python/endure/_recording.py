"""Reading recordings (`endure run --record`, Simulation.write_recording) into numpy arrays."""

import os

import numpy as np

from . import _endure


class Recording:
    """A decoded recording: one numpy array per column over frames.

    meta                  the header (scenario, scenario_hash, policy, seed, dt_s, arena, sites,
                          bins, stations, obstacles, battery capacities...), as a dict
    iteration             (F,) int64, the world iteration of each frame
    poses                 (F, 3, N) float64, x, y, theta per robot (the 3 x N layout per frame)
    energy_pct            (F, N) float64
    state                 (F, N) uint8, index into endure.ROBOT_STATES
    task                  (F, N) uint8, 0 none, 1 treasure, 2 charge
    task_target           (F, N) int32, claimed treasure or station, -1 for none
    carrying              (F, N) int32, treasure site of the carried item, -1 for none
    alive                 (F, N) bool
    treasure_available    (F, sites) bool
    treasures_delivered, treasure_value_delivered, deaths   (F,) running totals
    events                list of dicts (frame, iteration, kind, robot, treasure, bin, value)
    edges                 list of (E, 2) int32 arrays, communication edges per frame
    stations              list per frame of dicts (occupant, occupant_charging, queue)

    Poses and energy are stored as float32 in the file, so they are float precision.
    """

    def __init__(self, columns):
        self.__dict__.update(columns)

    @property
    def frame_count(self):
        return len(self.iteration)

    @property
    def robot_count(self):
        return self.energy_pct.shape[1]

    @property
    def time_s(self):
        """(F,) simulated time of each frame (s)."""
        return self.iteration * self.meta["dt_s"]

    def to_dataframe(self):
        """A pandas DataFrame in long form, one row per (frame, robot): iteration, time_s,
        robot, x, y, theta, energy_pct, state (name), task, task_target, carrying, alive.
        Needs pandas, which endure does not depend on."""
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError("Recording.to_dataframe() needs pandas (apt install "
                              "python3-pandas); the arrays are attributes of the Recording") from e
        frames, robots = self.energy_pct.shape
        states = np.array(_endure.ROBOT_STATES, dtype=object)
        return pd.DataFrame({
            "iteration": np.repeat(self.iteration, robots),
            "time_s": np.repeat(self.time_s, robots),
            "robot": np.tile(np.arange(robots), frames),
            "x": self.poses[:, 0, :].ravel(),
            "y": self.poses[:, 1, :].ravel(),
            "theta": self.poses[:, 2, :].ravel(),
            "energy_pct": self.energy_pct.ravel(),
            "state": states[self.state.ravel()],
            "task": self.task.ravel(),
            "task_target": self.task_target.ravel(),
            "carrying": self.carrying.ravel(),
            "alive": self.alive.ravel(),
        })

    def __repr__(self):
        return (f"<endure.Recording of {self.meta['scenario']!r} ({self.meta['policy']}, "
                f"seed {self.meta['seed']}): {self.frame_count} frames of "
                f"{self.robot_count} robots>")


def read_recording(path):
    """Reads a recording file into an endure.Recording (numpy arrays per column over frames).
    A file that is not a valid recording raises endure.InputError naming it."""
    return Recording(_endure.read_recording_columns(os.fspath(path)))
