# Distance-based formation control with the SI barrier with boundary (V2 style).
import numpy as np

import endure.rps.robotarium as robotarium
from endure.rps.utilities.barrier_certificates import create_si_barrier_certificate_with_boundary
from endure.rps.utilities.graph import completeGL, topological_neighbors
from endure.rps.utilities.misc import generate_random_poses
from endure.rps.utilities.transformations import create_si_to_uni_dynamics

N = 6
r = robotarium.Robotarium(number_of_robots=N, show_figure=False, sim_in_real_time=False,
                          initial_conditions=generate_random_poses(N, spacing=0.5))
L = completeGL(N)
spacing = 0.4
barrier = create_si_barrier_certificate_with_boundary()
si_to_uni = create_si_to_uni_dynamics()
for _ in range(300):
    x = r.get_poses()
    dxi = np.zeros((2, N))
    for i in range(N):
        for j in topological_neighbors(L, i):
            gap = x[:2, j] - x[:2, i]
            dxi[:, i] += (np.linalg.norm(gap) ** 2 - spacing ** 2) * gap
    norms = np.linalg.norm(dxi, axis=0)
    fast = norms > 0.75 * r.MAX_LINEAR_VELOCITY
    dxi[:, fast] *= 0.75 * r.MAX_LINEAR_VELOCITY / norms[fast]
    r.set_velocities(np.arange(N), si_to_uni(barrier(dxi, x[:2, :]), x))
    r.step()
r.debug()
