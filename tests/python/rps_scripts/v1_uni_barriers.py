# Robots swap sides under the classic unicycle barrier with boundary (v1 style, star imports).
import endure.rps_v1.robotarium as robotarium
from endure.rps_v1.utilities.transformations import *
from endure.rps_v1.utilities.barrier_certificates import *
from endure.rps_v1.utilities.misc import *
from endure.rps_v1.utilities.controllers import *

N = 5
initial_conditions = np.array(np.mat('1 0.5 -0.5 0 0.28; 0.8 -0.3 -0.75 0.1 0.34; 0 0 0 0 0'))
r = robotarium.Robotarium(number_of_robots=N, show_figure=True, initial_conditions=initial_conditions,
                          sim_in_real_time=False)
si_to_uni_dyn, uni_to_si_states = create_si_to_uni_mapping()
barrier = create_unicycle_barrier_certificate_with_boundary()
control = create_si_position_controller()
goals = -initial_conditions[:2, :]
for _ in range(150):
    x = r.get_poses()
    x_si = uni_to_si_states(x)
    dxu = barrier(si_to_uni_dyn(control(x_si, goals), x), x)
    r.set_velocities(np.arange(N), dxu)
    r.step()
r.call_at_scripts_end()
