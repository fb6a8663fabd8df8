# Classic go-to-pose with the CLF and hybrid controllers and at_pose (v1 style).
import numpy as np

import endure.rps_v1.robotarium as robotarium
from endure.rps_v1.utilities.barrier_certificates import create_unicycle_barrier_certificate
from endure.rps_v1.utilities.controllers import create_clf_unicycle_pose_controller, \
    create_hybrid_unicycle_pose_controller
from endure.rps_v1.utilities.misc import at_pose, generate_initial_conditions

N = 5
initial_conditions = generate_initial_conditions(N)
goals = generate_initial_conditions(N, width=2.0, height=1.2, spacing=0.5)
r = robotarium.Robotarium(number_of_robots=N, show_figure=False,
                          initial_conditions=initial_conditions, sim_in_real_time=False)
clf = create_clf_unicycle_pose_controller()
hybrid = create_hybrid_unicycle_pose_controller()
barrier = create_unicycle_barrier_certificate()
x = r.get_poses()
r.step()
steps = 0
while np.size(at_pose(x, goals)) != N and steps < 300:
    x = r.get_poses()
    dxu = clf(x, goals) if steps < 150 else hybrid(x, goals)
    dxu = np.nan_to_num(dxu)
    r.set_velocities(np.arange(N), barrier(dxu, x))
    r.step()
    steps += 1
r.call_at_scripts_end()
