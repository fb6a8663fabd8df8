"""Policies written in Python. A whole-world policy subclasses endure.Policy, has a `name` and
writes decide(world) -> endure.Commands (or None: every robot carries on). A distributed one
subclasses endure.Agent: one object per robot, act(view) -> endure.Command, reading only the
robot's own view (see endure.Agent).

`world` is an endure.World: the iteration, time_s and fresh numpy arrays of every robot's
poses (3, N), energy_pct, state, task (0 none, 1 treasure, 2 charge), task_treasure,
task_station, carrying (-1 for none) and alive, each treasure site's availability, each
station's occupant (-1 for none), queue length and service; `world.model` holds the scenario's
fixed part (treasures_m (S, 2), treasure_values, bins_m, stations_m, arrival_radius_m, dt_s,
min_energy_pct, comm_range_m, robots).

Pass an instance or a subclass as `policy=` to endure.run, endure.Simulation or a sweep's
endure.register_policy name; it runs in the simulator's loop, one decide() per iteration.
"""

import contextlib
import threading

import numpy as np

from . import _endure

# What each registered name makes for the next run: its class, or (while an instance is
# passed) that instance.
_makers = {}
_lock = threading.Lock()


class World:
    """The world one iteration sees (see endure.Policy)."""

    def __init__(self, fields):
        self.__dict__.update(fields)

    def __repr__(self):
        return f"endure.World(iteration={self.iteration}, robots={len(self.energy_pct)})"


class Commands:
    """One command per robot, as arrays: kind (uint8: KEEP, FETCH, CHARGE, WAIT_FOR_STATION,
    ESCAPE, RECONNECT, PARK, RELEASE), target (int32: the treasure site of FETCH, the station of
    CHARGE, the iterations of ESCAPE), charge_to_pct (float64: CHARGE's and WAIT's target),
    goal_m (N, 2: where ESCAPE, RECONNECT and PARK drive). All KEEP to start with."""

    KEEP, FETCH, CHARGE, WAIT_FOR_STATION, ESCAPE, RECONNECT, PARK, RELEASE = range(8)

    def __init__(self, robots):
        self.kind = np.zeros(robots, dtype=np.uint8)
        self.target = np.zeros(robots, dtype=np.int32)
        self.charge_to_pct = np.zeros(robots, dtype=np.float64)
        self.goal_m = np.zeros((robots, 2), dtype=np.float64)

    def fetch(self, robot, site):
        self.kind[robot] = self.FETCH
        self.target[robot] = site

    def charge(self, robot, station, to_pct=100.0):
        self.kind[robot] = self.CHARGE
        self.target[robot] = station
        self.charge_to_pct[robot] = to_pct


class Policy:
    """Base of a whole-world policy written in Python (see the module help).

    name          the policy's name in results (policy.name); by default the class name
    description   one line for `endure.policies()`; by default the docstring's first line
    """

    name = None
    description = None

    def decide(self, world):
        raise NotImplementedError("a Policy subclass writes decide(world)")

    def _decide(self, fields):
        return self.decide(World(fields))


class Command:
    """One robot's command (an endure.Agent's answer): kind (Commands.KEEP, FETCH, ...), target
    (site, station or escape iterations), charge_to_pct and goal_m, as in endure.Commands."""

    __slots__ = ("kind", "target", "charge_to_pct", "goal_m")

    def __init__(self, kind=0, target=0, charge_to_pct=0.0, goal_m=(0.0, 0.0)):
        self.kind, self.target, self.charge_to_pct, self.goal_m = kind, target, charge_to_pct, goal_m

    @classmethod
    def fetch(cls, site):
        return cls(Commands.FETCH, site)

    @classmethod
    def charge(cls, station, to_pct=100.0):
        return cls(Commands.CHARGE, station, to_pct)

    @classmethod
    def wait_for_station(cls, to_pct=100.0):
        return cls(Commands.WAIT_FOR_STATION, 0, to_pct)

    @classmethod
    def park(cls, goal_m):
        return cls(Commands.PARK, 0, 0.0, goal_m)

    @classmethod
    def release(cls):
        return cls(Commands.RELEASE)

    def _fields(self):
        return (int(self.kind), int(self.target), float(self.charge_to_pct),
                float(self.goal_m[0]), float(self.goal_m[1]))


_KEEP = (0, 0, 0.0, 0.0, 0.0)


class AgentView:
    """What one robot knows this iteration (see endure.Agent). Set `claim` (a site) and
    `bid_utility` to broadcast them in the robot's record."""

    def __init__(self, fields):
        self.__dict__.update(fields)
        self.claim = -1
        self.bid_utility = 0.0


class Agent:
    """Base of a distributed policy written in Python: one object per robot, made as
    cls(robot), asked act(view) -> endure.Command (or None: carry on) each iteration.

    The view holds only what the robot may know: robot, iteration, time_s; its own pose
    (x, y, theta), energy_pct, state, task, task_treasure, task_station, carrying, holds_pad
    (its station has given it the pad); the freshest record it heard of each robot, itself
    included, as arrays heard_about, heard_stamp, heard_position_m (H, 2), heard_energy_pct,
    heard_state, heard_claim, heard_station, heard_bid_utility, heard_hops; its neighbours now;
    stations_in_service; and `model` (the scenario's fixed part, as for endure.Policy). Records
    travel over the scenario's message network (range, loss, delay, hop horizon): what it hears
    at iteration t was written at t-1 or before. Setting view.claim and view.bid_utility puts
    them in the record the robot broadcasts.
    """

    name = None
    description = None

    def __init__(self, robot):
        self.robot = robot

    def act(self, view):
        raise NotImplementedError("an Agent subclass writes act(view)")

    def _act(self, fields):
        view = AgentView(fields)
        command = self.act(view)
        return (_KEEP if command is None else command._fields(), int(view.claim),
                float(view.bid_utility))


def _policy_name(cls):
    return cls.name or cls.__name__


def _make(name, robot=None):
    with _lock:
        maker = _makers[name]
    if robot is not None:
        return maker(robot)
    return maker() if isinstance(maker, type) else maker


def register_policy(policy):
    """Adds a Policy subclass to the policy table under its name, for runs, Simulations and
    sweeps (in this process; a worker process registers it again by importing the module that
    does). Registering the same class again does nothing; another class under a taken name is a
    ValueError. Returns the name."""
    if not (isinstance(policy, type) and issubclass(policy, (Policy, Agent))):
        raise TypeError(f"register_policy: expected a subclass of endure.Policy or "
                        f"endure.Agent, got {policy!r}")
    name = _policy_name(policy)
    with _lock:
        known = _makers.get(name)
        if known is not None and known is not policy and not isinstance(known, policy):
            raise ValueError(f"policy name {name!r} is taken by {known!r}")
        if known is None:
            doc = (policy.description or (policy.__doc__ or "").strip().split("\n")[0]
                   or "a policy written in Python")
            register = (_endure.register_python_agent_policy if issubclass(policy, Agent)
                        else _endure.register_python_policy)
            register(name, doc, _make)
        _makers[name] = policy
    return name


@contextlib.contextmanager
def policy_for_run(policy):
    """The name a policy= argument runs under: a name stays, a Policy subclass is registered,
    and an instance is registered by its class and is the object the runs started inside the
    `with` use (its class's makes its own again after)."""
    if policy is None or isinstance(policy, str):
        yield policy
    elif isinstance(policy, type):
        yield register_policy(policy)
    elif isinstance(policy, Policy):
        name = register_policy(type(policy))
        with _lock:
            previous, _makers[name] = _makers[name], policy
        try:
            yield name
        finally:
            with _lock:
                _makers[name] = previous
    elif isinstance(policy, Agent):
        raise TypeError("policy: an endure.Agent runs one per robot: pass its class")
    else:
        raise TypeError(f"policy: expected a name, an endure.Policy subclass or instance, or "
                        f"an endure.Agent subclass, got {policy!r}")
