# Robots swap between antipodal points on an ellipse under the unicycle barrier with boundary,
# in the style of upstream's V2 barrier example; only the rps imports name endure.rps.
import numpy as np

import endure.rps.robotarium as robotarium
from endure.rps.utilities.barrier_certificates import create_uni_barrier_certificate_with_boundary
from endure.rps.utilities.controllers import create_si_position_controller
from endure.rps.utilities.transformations import create_si_to_uni_dynamics

N = 10
iterations = 300
r = robotarium.Robotarium(number_of_robots=N, show_figure=False, sim_in_real_time=False)
control = create_si_position_controller(x_velocity_gain=0.8, y_velocity_gain=0.8,
                                        velocity_magnitude_limit=0.15)
si_to_uni = create_si_to_uni_dynamics(linear_velocity_gain=1.0, angular_velocity_limit=np.pi)
barrier = create_uni_barrier_certificate_with_boundary(safety_radius=0.12, barrier_gain=150.0,
                                                       projection_distance=0.03)
angles = 2 * np.pi * np.arange(1, 2 * N, 2) / (2 * N)
ring = np.vstack([np.hstack([np.cos(angles), np.cos(angles + np.pi)]),
                  0.8 * np.hstack([np.sin(angles), np.sin(angles + np.pi)])])
flag = 0
goal = ring[:, :N]
for _ in range(iterations):
    x = r.get_poses()
    if np.linalg.norm(goal - x[:2, :], 1) < 0.03:
        flag = 1 - flag
    goal = ring[:, :N] if flag == 0 else ring[:, N:]
    dxu = barrier(si_to_uni(control(x[:2, :], goal), x), x)
    r.set_velocities(np.arange(N), dxu)
    r.step()
r.debug()
