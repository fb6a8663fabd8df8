# Classic consensus on cycle_GL with the single-integrator barrier (v1 style).
import numpy as np

import endure.rps_v1.robotarium as robotarium
from endure.rps_v1.utilities.barrier_certificates import \
    create_single_integrator_barrier_certificate_with_boundary
from endure.rps_v1.utilities.graph import cycle_GL, topological_neighbors
from endure.rps_v1.utilities.transformations import create_si_to_uni_mapping

N = 12
r = robotarium.Robotarium(number_of_robots=N, show_figure=False, sim_in_real_time=False)
L = cycle_GL(N)
si_to_uni_dyn, uni_to_si_states = create_si_to_uni_mapping()
barrier = create_single_integrator_barrier_certificate_with_boundary()
for _ in range(300):
    x = r.get_poses()
    xi = uni_to_si_states(x)
    dxi = np.zeros((2, N))
    for i in range(N):
        for j in topological_neighbors(L, i):
            dxi[:, i] += xi[:, j] - xi[:, i]
    r.set_velocities(np.arange(N), si_to_uni_dyn(barrier(dxi, xi), x))
    r.step()
r.call_at_scripts_end()
