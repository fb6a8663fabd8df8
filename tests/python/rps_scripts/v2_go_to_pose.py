# Random goal poses reached with the hybrid pose controller under the barrier (V2 style).
import numpy as np

import endure.rps.robotarium as robotarium
from endure.rps.utilities.barrier_certificates import create_uni_barrier_certificate_with_boundary
from endure.rps.utilities.controllers import create_pose_controller_clf, create_pose_controller_hybrid
from endure.rps.utilities.misc import create_at_pose, generate_random_poses

N = 3
start = generate_random_poses(N, spacing=0.5)
r = robotarium.Robotarium(number_of_robots=N, show_figure=False, initial_conditions=start,
                          sim_in_real_time=False)
barrier = create_uni_barrier_certificate_with_boundary()
hybrid = create_pose_controller_hybrid(position_error=0.05, rotation_error=0.2)
clf = create_pose_controller_clf()
at_pose = create_at_pose(position_error=0.05, rotation_error=0.2)
width = r.BOUNDARIES[1] - r.BOUNDARIES[0] - 3 * r.ROBOT_DIAMETER
height = r.BOUNDARIES[3] - r.BOUNDARIES[2] - 3 * r.ROBOT_DIAMETER
goals = generate_random_poses(N, width=width, height=height, spacing=0.5)
x = r.get_poses()
r.step()
steps = 0
while not at_pose(x, goals)[0] and steps < 100:
    x = r.get_poses()
    controller = hybrid if steps % 2 == 0 else clf
    r.set_velocities(np.arange(N), barrier(controller(x, goals), x))
    r.step()
    steps += 1
r.debug()
