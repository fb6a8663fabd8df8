# Robots driven at a far goal under the classic differential-drive barrier (v1 style).
import numpy as np

import endure.rps_v1.robotarium as robotarium
from endure.rps_v1.utilities.barrier_certificates import \
    create_unicycle_differential_drive_barrier_certificate_with_boundary
from endure.rps_v1.utilities.controllers import create_clf_unicycle_position_controller

N = 5
r = robotarium.Robotarium(number_of_robots=N, show_figure=False, sim_in_real_time=False)
goals = np.array(np.mat('5 5 5 5 5; 5 5 5 5 5; 0 0 0 0 0'))
control = create_clf_unicycle_position_controller()
barrier = create_unicycle_differential_drive_barrier_certificate_with_boundary()
x = r.get_poses()
r.step()
for _ in range(200):
    x = r.get_poses()
    r.set_velocities(np.arange(N), barrier(control(x, goals[:2][:]), x))
    r.step()
r.call_at_scripts_end()
