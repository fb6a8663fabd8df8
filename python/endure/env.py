"""Learning environments over endure's worlds, in the shapes of Gymnasium and PettingZoo
(without importing either: neither is packaged in Debian).

Each step every robot gets an action, an int:
    0                carry on with its current task
    1 .. S           fetch treasure site a - 1 (ignored while it carries a treasure)
    S + 1 .. S + K   go and charge to 100% at station a - 1 - S (a carried treasure is dropped)
Actions of dead robots are ignored. The world then runs `iterations_per_step` simulator
iterations of 0.033 s as always: planner, barrier certificate, energy, arrivals.

A robot's observation is float32, D = 9 + S + K values: x_m, y_m, cos(theta), sin(theta), its
energy as a fraction of 100%, carrying, fetching, charging, alive (0/1 each), then each site's
availability and each station's busy flag (an occupant or a queue).

A robot's reward is the treasure value it delivered during the step, minus `death_penalty` in
the step it dies (its battery reached 0; it stays dead). An episode ends when every robot is
dead (terminated) or after `max_steps` steps (truncated).

    ParallelEnv         one world, the PettingZoo parallel API (dicts keyed "robot_0", ...)
    Env                 one world, the Gymnasium API (a (N,) action array, a (N, D) observation,
                        the team's reward)
    VectorEnv           M worlds stepped together in C++ across the cores: arrays (M, N, ...)
"""

import numpy as np

from . import _convert, _endure

__all__ = ["Discrete", "Box", "ParallelEnv", "Env", "VectorEnv"]


class Discrete:
    """The integers 0 .. n-1 (the shape of gymnasium.spaces.Discrete)."""

    def __init__(self, n, seed=None):
        self.n = int(n)
        self.shape = ()
        self.dtype = np.int64
        self._rng = np.random.default_rng(seed)

    def sample(self):
        return int(self._rng.integers(self.n))

    def contains(self, x):
        return isinstance(x, (int, np.integer)) and 0 <= x < self.n

    def __repr__(self):
        return f"Discrete({self.n})"


class Box:
    """Arrays of `shape` with values in [low, high] (the shape of gymnasium.spaces.Box)."""

    def __init__(self, low, high, shape, dtype=np.float32, seed=None):
        self.low = np.full(shape, low, dtype=dtype)
        self.high = np.full(shape, high, dtype=dtype)
        self.shape = tuple(shape)
        self.dtype = dtype
        self._rng = np.random.default_rng(seed)

    def sample(self):
        low = np.where(np.isfinite(self.low), self.low, -1.0)
        high = np.where(np.isfinite(self.high), self.high, 1.0)
        return self._rng.uniform(low, high).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.shape}, {np.dtype(self.dtype).name})"


class VectorEnv:
    """M independent worlds of one scenario, stepped together in C++ on `threads` threads
    (default: every core), returning arrays shaped (num_envs, robots, ...).

    reset(seed) -> (observations (M, N, D), infos); world m starts from seed + m.
    step(actions (M, N) ints) -> (observations, rewards (M, N), terminations (M, N) bool: dead,
    truncations (M, N) bool, infos); infos["done"] (M,) says which worlds' episodes ended. With
    autoreset (the default) such a world is reset in the same step (its k-th episode from
    seed + m + k*M) and the observation returned is the new episode's first; without, it is the
    ended episode's last and reset() must come before the next step. Results do not depend on
    `threads`.
    """

    def __init__(self, num_envs=1, scenario=None, overrides={}, iterations_per_step=1,
                 max_steps=3000, death_penalty=10.0, threads=None, seed=1, autoreset=True):
        for name, value in (("num_envs", num_envs), ("iterations_per_step", iterations_per_step),
                            ("max_steps", max_steps)):
            if _convert.whole_number(name, value) < 1:
                raise _convert.input_error(name, f"expected at least 1, got {value!r}")
        self._env = _endure.VectorEnv(
            _convert.scenario_argument(scenario), overrides,
            _convert.whole_number("num_envs", num_envs),
            _convert.whole_number("iterations_per_step", iterations_per_step),
            _convert.whole_number("max_steps", max_steps), float(death_penalty),
            _convert.whole_number("threads", threads, none_means=0),
            _convert.whole_number("seed", seed), bool(autoreset))
        self.num_envs = self._env.num_envs
        self.robots = self._env.robot_count
        self.sites = self._env.sites
        self.stations = self._env.stations
        self.single_action_space = Discrete(self._env.action_count, seed=seed)
        self.single_observation_space = Box(-np.inf, np.inf, (self._env.observation_size,))
        self._seed = seed
        self._reset_before = False

    @property
    def threads(self):
        return self._env.threads

    @property
    def ignored_actions(self):
        return self._env.ignored_actions

    def reset(self, seed=None, options=None):
        """Fresh worlds, world m from seed + m; without a seed, the seeds after the last
        reset's (the first reset uses the constructor's), so each reset is a new episode."""
        if seed is not None:
            self._seed = _convert.whole_number("seed", seed)
        elif self._reset_before:
            self._seed += self.num_envs
        self._reset_before = True
        return self._env.reset(self._seed), {}

    def step(self, actions):
        actions = np.asarray(actions)
        if not np.issubdtype(actions.dtype, np.integer):
            raise TypeError(f"actions: expected integers, got {actions.dtype}")
        obs, reward, dead, done, truncated = self._env.step(actions.astype(np.int32, copy=False))
        truncations = np.repeat(truncated[:, None], self.robots, axis=1)
        return obs, reward, dead, truncations, {"done": done}

    def random_actions(self, rng):
        """Uniformly random actions, (M, N), from numpy Generator `rng`."""
        return rng.integers(self._env.action_count, size=(self.num_envs, self.robots),
                            dtype=np.int32)


class ParallelEnv:
    """One world in the PettingZoo parallel API: agents "robot_0" ... "robot_{N-1}"; a robot
    leaves `agents` once dead. reset(seed) -> (observations, infos); step(actions) ->
    (observations, rewards, terminations, truncations, infos), each a dict by agent (a missing
    action means 0, carry on)."""

    metadata = {"name": "endure_foraging_v0"}

    def __init__(self, scenario=None, overrides={}, iterations_per_step=1, max_steps=3000,
                 death_penalty=10.0, seed=1):
        self._vector = VectorEnv(1, scenario, overrides, iterations_per_step, max_steps,
                                 death_penalty, threads=1, seed=seed, autoreset=False)
        self.possible_agents = [f"robot_{i}" for i in range(self._vector.robots)]
        self.agents = list(self.possible_agents)
        self._done = False

    def observation_space(self, agent):
        return self._vector.single_observation_space

    def action_space(self, agent):
        return self._vector.single_action_space

    def _by_agent(self, array):
        return {a: array[i] for i, a in enumerate(self.possible_agents) if a in self.agents}

    def reset(self, seed=None, options=None):
        obs, _ = self._vector.reset(seed)
        self.agents = list(self.possible_agents)
        self._done = False
        return self._by_agent(obs[0]), {a: {} for a in self.agents}

    def step(self, actions):
        if self._done:
            raise RuntimeError("step() after the episode ended: call reset()")
        a = np.zeros((1, len(self.possible_agents)), dtype=np.int32)
        for agent, action in actions.items():
            a[0, self.possible_agents.index(agent)] = action
        live = list(self.agents)
        obs, reward, dead, truncated, infos = self._vector.step(a)
        self._done = bool(infos["done"][0])
        index = {agent: i for i, agent in enumerate(self.possible_agents)}
        out = ({a: obs[0, index[a]] for a in live}, {a: float(reward[0, index[a]]) for a in live},
               {a: bool(dead[0, index[a]]) for a in live},
               {a: bool(truncated[0, index[a]]) for a in live}, {a: {} for a in live})
        self.agents = [a for a in live if not out[2][a] and not out[3][a]]
        return out


class Env:
    """One world in the Gymnasium API: the action is an (N,) int array, one per robot, the
    observation (N, D), the reward the team's sum. reset(seed) -> (observation, info);
    step(action) -> (observation, reward, terminated: all dead, truncated, info)."""

    def __init__(self, scenario=None, overrides={}, iterations_per_step=1, max_steps=3000,
                 death_penalty=10.0, seed=1):
        self._vector = VectorEnv(1, scenario, overrides, iterations_per_step, max_steps,
                                 death_penalty, threads=1, seed=seed, autoreset=False)
        n, d = self._vector.robots, self._vector.single_observation_space.shape[0]
        self.observation_space = Box(-np.inf, np.inf, (n, d))
        self.action_space = [self._vector.single_action_space] * n
        self._done = False

    def reset(self, seed=None, options=None):
        obs, _ = self._vector.reset(seed)
        self._done = False
        return obs[0], {}

    def step(self, action):
        if self._done:
            raise RuntimeError("step() after the episode ended: call reset()")
        obs, reward, dead, truncated, infos = self._vector.step(np.asarray(action)[None, :])
        self._done = bool(infos["done"][0])
        terminated = bool(dead[0].all())
        return obs[0], float(reward[0].sum()), terminated, bool(truncated[0, 0]), {}
