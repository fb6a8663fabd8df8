"""The classic API's robust barrier (rps.utilities.barrier_certificates2): the differential-drive
wheel-speed QP, solved exactly (upstream needs the quadprog package for it)."""

import numpy as np

from endure.rps_v1.utilities.barrier_certificates import robust_barrier_qp


def create_robust_barriers(max_num_obstacles=100, max_num_robots=30, d=5, wheel_vel_limit=12.5,
                           base_length=0.105, wheel_radius=0.016, projection_distance=0.05,
                           gamma=150, safety_radius=0.12):
    """f(dxu, x, obstacles) -> safe dxu (an empty list for no robots)."""

    def robust_barriers(dxu, x, obstacles):
        if np.size(dxu[0, :]) == 0:
            return []
        return robust_barrier_qp(dxu, x, obstacles, d, wheel_vel_limit, base_length,
                                 wheel_radius, projection_distance, gamma, safety_radius)

    return robust_barriers
