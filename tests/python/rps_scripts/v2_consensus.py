# Consensus on a cycle graph through the look-ahead mapping (V2 style), with the sensors read.
import numpy as np

import endure.rps.robotarium as robotarium
from endure.rps.utilities.graph import cycleGL, topological_neighbors
from endure.rps.utilities.transformations import create_si_to_uni_mapping

N = 12
r = robotarium.Robotarium(number_of_robots=N, show_figure=False, sim_in_real_time=False)
L = cycleGL(N)
si_to_uni, uni_to_si = create_si_to_uni_mapping()
for _ in range(300):
    x = r.get_poses()
    xi = uni_to_si(x)
    dxi = np.zeros((2, N))
    for i in range(N):
        for j in topological_neighbors(L, i):
            dxi[:, i] += xi[:, j] - xi[:, i]
    r.set_velocities(np.arange(N), si_to_uni(dxi, x))
    r.step()
    encoders, gyros = r.get_encoders(), r.get_gyros()
    assert encoders.shape == (2, N) and gyros.shape == (3, N)
r.debug()
