# One robot with distance sensors driving at a wall, reading every sensor (V2 style).
import numpy as np

import endure.rps.robotarium as robotarium
from endure.rps.utilities.controllers import create_si_position_controller
from endure.rps.utilities.misc import create_at_position
from endure.rps.utilities.transformations import create_si_to_uni_dynamics

walls = np.array([[[1.0, -0.8], [1.0, 0.8]]])
r = robotarium.Robotarium(number_of_robots=2, show_figure=False, sim_in_real_time=False,
                          use_distance_sensors=True, obstacles=walls, show_distance_rays=True,
                          initial_conditions=np.array([[-0.5, -0.5], [0.2, -0.4], [0.0, 0.0]]))
control = create_si_position_controller()
si_to_uni = create_si_to_uni_dynamics()
at_position = create_at_position()
goal = np.array([[0.8, 0.8], [0.2, -0.4]])
for _ in range(100):
    x = r.get_poses()
    if at_position(x, goal)[0]:
        break
    r.set_velocities(np.arange(2), si_to_uni(control(x[:2, :], goal), x))
    r.step()
    readings = (r.get_distances(), r.get_distance_endpoints(), r.get_accelerations(),
                r.get_magnetic_fields(), r.get_orientations())
print("forward reading", r.get_distances()[3])
r.debug()
