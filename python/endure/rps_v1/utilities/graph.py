"""Graph Laplacians and neighbour queries (classic rps.utilities.graph). The random graphs draw
from numpy's global state as upstream does (randint per tree node, then one permutation)."""

import numpy as np


def _count(n, name, function):
    assert isinstance(n, int), (f"In the {function} function, {name} must be an integer. "
                                f"Received type {type(n).__name__}.")


def _path(N):
    ones = np.ones(N - 1)
    return 2 * np.identity(N) - np.diag(ones, 1) - np.diag(ones, -1)


def cycle_GL(N):
    """Laplacian of the cycle on N nodes."""
    _count(N, "the number of nodes (N)", "cycle_GL")
    assert N > 0, f"In the cycle_GL function, number of nodes (N) must be positive. Received {N!r}."
    L = _path(N)
    L[N - 1, 0] = -1
    L[0, N - 1] = -1
    return L


def lineGL(N):
    """Laplacian of the path on N nodes."""
    _count(N, "the number of nodes (N)", "lineGL")
    assert N > 0, f"In the lineGL function, number of nodes (N) must be positive. Received {N!r}."
    L = _path(N)
    L[0, 0] = 1
    L[N - 1, N - 1] = 1
    return L


def completeGL(N):
    """Laplacian of the complete graph on N nodes."""
    _count(N, "the number of nodes (N)", "completeGL")
    assert N > 0, f"In the completeGL function, number of nodes (N) must be positive. Received {N!r}."
    return N * np.identity(N) - np.ones((N, N))


def _add_edges(L, rows, cols, e):
    count = min(e, len(rows))
    if count <= 0:
        return L
    for index in np.random.permutation(len(rows))[:count]:
        i, j = rows[index], cols[index]
        L[i, j] = -1
        L[j, i] = -1
        L[i, i] += 1
        L[j, j] += 1
    return L


def random_connectedGL(v, e):
    """A random connected graph on v nodes (node i joins a random earlier one) plus up to e
    random extra edges."""
    _count(v, "the number of vertices (v)", "random_connectedGL")
    _count(e, "the number of additional edges (e)", "random_connectedGL")
    assert v > 0, f"In the random_connectedGL function, v must be positive. Received {v!r}."
    assert e >= 0, f"In the random_connectedGL function, e must not be negative. Received {e!r}."
    L = np.zeros((v, v))
    for i in range(1, v):
        j = np.random.randint(i, size=(1, 1))
        L[i, j] = -1
        L[j, i] = -1
        L[i, i] += 1
        L[j, j] = L[j, j] + 1
    upper = np.copy(L)
    upper[np.tril_indices(v)] = 1
    rows, cols = np.where(np.logical_xor(upper, 1))
    return _add_edges(L, rows, cols, e)


def randomGL(v, e):
    """A random graph of up to e edges on v nodes."""
    rows, cols = np.where(np.tril(np.ones((v, v))) == 0)
    return _add_edges(np.zeros((v, v)), rows, cols, e)


def topological_neighbors(L, agent):
    """Indices of the agent's neighbours in L. As upstream, L[agent, agent] is set to 0 in
    the caller's matrix."""
    assert isinstance(L, np.ndarray), ("In the topological_neighbors function, the graph "
                                       f"Laplacian (L) must be a numpy ndarray. Received type "
                                       f"{type(L).__name__}.")
    _count(agent, "the agent number (agent)", "topological_neighbors")
    assert 0 <= agent <= L.shape[0], ("In the topological_neighbors function, the agent number "
                                      f"must be within the Laplacian's size. Received {agent!r} "
                                      f"for a {L.shape[0]} x {L.shape[1]} Laplacian.")
    row = L[agent, :]
    row[agent] = 0
    return np.where(row != 0)[0]


def delta_disk_neighbors(poses, agent, delta):
    """Indices of the agents other than `agent` within delta (m) of it."""
    assert isinstance(poses, np.ndarray), ("In the delta_disk_neighbors function, the robot "
                                           f"poses must be a numpy ndarray. Received type "
                                           f"{type(poses).__name__}.")
    _count(agent, "the agent number (agent)", "delta_disk_neighbors")
    assert isinstance(delta, (int, float)), ("In the delta_disk_neighbors function, delta must be "
                                             f"an integer or float. Received type "
                                             f"{type(delta).__name__}.")
    assert agent >= 0 and delta >= 0 and agent <= poses.shape[1], (
        f"In the delta_disk_neighbors function, agent ({agent!r}) must index the poses and "
        f"delta ({delta!r}) must not be negative.")
    agents = np.arange(poses.shape[1])
    near = np.linalg.norm(poses[:2, :] - poses[:2, [agent]], axis=0) <= delta
    near[agent] = False
    return agents[near]
