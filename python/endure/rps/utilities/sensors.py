"""The seven time-of-flight distance sensors (rps.utilities.sensors, V2).

A ray of distance_sensor_range leaves each sensor; its true reading is the nearest hit on a
line-segment obstacle (M x 2 x 2: obstacles[k, 0] start, obstacles[k, 1] end) or, with robots,
on another robot's disc. A ray that hits something is then dropped (-1) with probability
dropout, replaced by a uniform outlier with probability outlier, else read with Gaussian noise
of error * distance, clipped to [0, range]; a ray that hits nothing reads -1. The random draws
(rand, rand, uniform or randn) are made ray by ray, robot by robot, as upstream makes them.
"""

import numpy as np


def _rays(poses, orientation, distance_range):
    """Start points (2 x 7 x N) and ray vectors (2 x 7 x N) of every sensor."""
    n = poses.shape[1]
    starts = np.empty((2, orientation.shape[1], n))
    rays = np.empty_like(starts)
    for i in range(n):
        c, s = np.cos(poses[2, i]), np.sin(poses[2, i])
        rotation = np.array([[c, -s], [s, c]])
        for j in range(orientation.shape[1]):
            start = rotation @ orientation[:2, j] + poses[:2, i]
            angle = poses[2, i] + orientation[2, j]
            end = start + distance_range * np.array([np.cos(angle), np.sin(angle)])
            starts[:, j, i] = start
            rays[:, j, i] = end - start
    return starts, rays


def _segment_hit(start, ray, obstacles, nearest):
    if obstacles is None or obstacles.size == 0:
        return nearest
    for segment in obstacles:
        a, e = segment[0, :], segment[1, :]
        along = e - a
        cross = ray[0] * along[1] - ray[1] * along[0]
        if abs(cross) < 1e-10:
            continue  # parallel
        gap = a - start
        t = (gap[0] * along[1] - gap[1] * along[0]) / cross
        u = (gap[0] * ray[1] - gap[1] * ray[0]) / cross
        if 0 <= t <= 1 and 0 <= u <= 1:
            nearest = min(nearest, np.linalg.norm((start + t * ray) - start))
    return nearest


def _reading(true_distance, distance_range, error, dropout, outlier):
    if not true_distance < distance_range:
        return -1
    if np.random.rand() < dropout:
        return -1
    if np.random.rand() < outlier:
        return np.random.uniform(0, distance_range)
    noise = error * true_distance * np.random.randn()
    return np.clip(true_distance + noise, 0, distance_range)


def simulate_distance_sensors_without_robots(poses, obstacles, distance_sensors_orientation,
                                             distance_sensor_range, distance_sensor_error,
                                             distance_sensor_dropout_prob,
                                             distance_sensor_outlier_prob):
    """7 x N readings (m, -1 for none) against the obstacles only."""
    n = poses.shape[1]
    count = distance_sensors_orientation.shape[1]
    starts, rays = _rays(poses, distance_sensors_orientation, distance_sensor_range)
    readings = np.zeros((count, n))
    for i in range(n):
        for j in range(count):
            nearest = _segment_hit(starts[:, j, i], rays[:, j, i], obstacles,
                                   distance_sensor_range)
            readings[j, i] = _reading(nearest, distance_sensor_range, distance_sensor_error,
                                      distance_sensor_dropout_prob, distance_sensor_outlier_prob)
    return readings


def simulate_distance_sensors(poses, obstacles, distance_sensors_orientation, robot_diameter,
                              robot_center_offset, distance_sensor_range, distance_sensor_error,
                              distance_sensor_dropout_prob, distance_sensor_outlier_prob):
    """7 x N readings (m, -1 for none) against the obstacles and the other robots (discs of
    robot_diameter centred robot_center_offset ahead of each axle, where the rays start too)."""
    n = poses.shape[1]
    count = distance_sensors_orientation.shape[1]
    centred = poses.copy()
    centred[:2, :] += robot_center_offset * np.array([np.cos(poses[2, :]), np.sin(poses[2, :])])
    starts, rays = _rays(centred, distance_sensors_orientation, distance_sensor_range)
    radius = robot_diameter / 2
    readings = np.zeros((count, n))
    for i in range(n):
        for j in range(count):
            start, ray = starts[:, j, i], rays[:, j, i]
            length = np.linalg.norm(ray)
            unit = ray / length
            nearest = _segment_hit(start, ray, obstacles, distance_sensor_range)
            for m in range(n):
                if m == i:
                    continue
                centre = centred[:2, m]
                along = np.dot(centre - start, unit)
                if 0 <= along <= length:
                    off = np.linalg.norm((start + along * unit) - centre)
                    if off <= radius:
                        hit = along - np.sqrt(radius ** 2 - off ** 2)
                        if hit >= 0:
                            nearest = min(nearest, hit)
            readings[j, i] = _reading(nearest, distance_sensor_range, distance_sensor_error,
                                      distance_sensor_dropout_prob, distance_sensor_outlier_prob)
    return readings
