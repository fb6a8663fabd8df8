"""Graph Laplacians and neighbour queries (rps.utilities.graph, V2). The random graphs draw from
numpy's global state as the reference does (randint per tree node, then one shuffle)."""

import numpy as np


def _connect(L, i, j):
    L[i, j] = -1
    L[j, i] = -1
    L[i, i] += 1
    L[j, j] += 1


def completeGL(n):
    """Laplacian of the complete graph on n nodes: n I - 1 1'."""
    assert isinstance(n, int) and n > 0, "n must be a positive integer."
    return n * np.eye(n) - np.ones((n, n))


def _path(n):
    return 2 * np.eye(n) - np.diag(np.ones(n - 1), 1) - np.diag(np.ones(n - 1), -1)


def cycleGL(n):
    """Laplacian of the cycle 0 - 1 - ... - (n-1) - 0."""
    assert isinstance(n, int) and n >= 3, "n must be an integer >= 3."
    L = _path(n)
    L[0, n - 1] = -1
    L[n - 1, 0] = -1
    return L


def lineGL(n):
    """Laplacian of the path 0 - 1 - ... - (n-1)."""
    assert isinstance(n, int) and n >= 2, "n must be an integer >= 2."
    L = _path(n)
    L[0, 0] = 1
    L[n - 1, n - 1] = 1
    return L


def _add_random_edges(L, candidates, e):
    count = min(e, len(candidates))
    if count > 0:
        np.random.shuffle(candidates)
        for i, j in candidates[:count]:
            _connect(L, i, j)
    return L


def random_connectedGL(v, e):
    """A random connected graph: node i joins a random earlier node, then up to e extra edges
    among the remaining pairs."""
    assert isinstance(v, int) and v > 0, "v must be a positive integer."
    assert isinstance(e, int) and e >= 0, "e must be a non-negative integer."
    L = np.zeros((v, v))
    for i in range(1, v):
        _connect(L, i, np.random.randint(0, i))
    return _add_random_edges(L, np.argwhere(np.triu(L == 0, 1)), e)


def randomGL(v, e):
    """A random graph of up to e edges among all pairs (may be disconnected)."""
    assert isinstance(v, int) and v > 0, "v must be a positive integer."
    assert isinstance(e, int) and e >= 0, "e must be a non-negative integer."
    L = np.zeros((v, v))
    return _add_random_edges(L, np.argwhere(np.triu(np.ones((v, v)), 1)), e)


def delta_disk_neighbors(poses, agent, delta):
    """Indices of the agents other than `agent` within delta (m) of it."""
    n = poses.shape[1]
    assert 0 <= agent < n, f"agent ({agent}) must be between 0 and {n - 1}."
    others = np.concatenate((np.arange(agent), np.arange(agent + 1, n)))
    if len(others) == 0:
        return np.array([], dtype=int)
    distances = np.linalg.norm(poses[:2, others] - poses[:2, agent:agent + 1], axis=0)
    return others[distances <= delta]


def topological_neighbors(L, agent):
    """Indices of the agent's neighbours in the Laplacian L (nonzero off-diagonal entries)."""
    n = L.shape[0]
    assert 0 <= agent < n, f"agent ({agent}) must be between 0 and {n - 1}."
    row = np.array(L[agent, :], copy=True)
    row[agent] = 0
    return np.where(row != 0)[0]
