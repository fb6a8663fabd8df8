"""Whole-world policies written in Python: endure.Policy subclasses run by name or instance in
endure.run, endure.Simulation and sweeps, and bad commands are errors naming the robot."""

import numpy as np
import pytest

import endure


class Nearest(endure.Policy):
    """Idle robots fetch the nearest free site; low ones charge at the nearest station."""

    name = "py-nearest"

    def __init__(self):
        self.calls = 0

    def decide(self, world):
        self.calls += 1
        commands = endure.Commands(len(world.alive))
        xy = world.poses[:2].T
        taken = set(world.task_treasure[world.task_treasure >= 0].tolist())
        for i in np.flatnonzero(world.alive):
            if world.energy_pct[i] < 40 and world.task[i] != 2 and world.carrying[i] < 0:
                d = np.linalg.norm(world.model["stations_m"] - xy[i], axis=1)
                commands.charge(i, int(np.argmin(d)))
            elif world.task[i] == 0:
                d = np.linalg.norm(world.model["treasures_m"] - xy[i], axis=1)
                for j in np.argsort(d):
                    if world.treasure_available[j] and int(j) not in taken:
                        commands.fetch(i, int(j))
                        taken.add(int(j))
                        break
        return commands


class Idle(endure.Policy):
    name = "py-idle"

    def decide(self, world):
        return None


class FetchNowhere(endure.Policy):
    name = "py-bad"

    def decide(self, world):
        commands = endure.Commands(len(world.alive))
        commands.fetch(0, 99)
        return commands


def test_a_python_policy_runs_by_class_and_is_deterministic():
    a = endure.run(policy=Nearest, iterations=2000, seed=2)
    b = endure.run(policy="py-nearest", iterations=2000, seed=2)
    assert a == b
    assert a["policy"] == "py-nearest"
    assert a["treasures_delivered"] > 0
    idle = endure.run(policy=Idle, iterations=2000, seed=2)
    assert idle["treasures_delivered"] == 0


def test_an_instance_is_asked_once_per_iteration_in_a_simulation():
    policy = Nearest()
    sim = endure.Simulation(policy=policy, seed=1)
    sim.step(250)
    assert policy.calls == 250
    assert sim.metrics()["policy"] == "py-nearest"
    # The class makes fresh objects again for later runs.
    endure.run(policy="py-nearest", iterations=10)
    assert policy.calls == 250


def test_the_world_is_what_the_simulation_shows():
    seen = []

    class Spy(endure.Policy):
        name = "py-spy"

        def decide(self, world):
            seen.append(world)

    sim = endure.Simulation(policy=Spy(), seed=1)
    sim.step(3)
    w = seen[-1]
    assert w.iteration == 2 and w.time_s == pytest.approx(2 * 0.033)
    assert w.poses.shape == (3, 5) and w.model["treasures_m"].shape == (5, 2)
    assert w.station_occupant.tolist() == [-1, -1]
    assert seen[0].poses is not seen[1].poses  # each iteration a copy the policy may keep


def test_bad_commands_name_the_robot():
    with pytest.raises(ValueError, match="robot 0: fetch of treasure site 99, which does not"):
        endure.run(policy=FetchNowhere, iterations=5)


def test_a_taken_name_is_refused():
    class Other(endure.Policy):
        name = "py-nearest"

        def decide(self, world):
            return None

    with pytest.raises(ValueError, match="taken"):
        endure.register_policy(Other)
    with pytest.raises(TypeError):
        endure.run(policy=42)
    with pytest.raises(TypeError):
        endure.register_policy(int)


def test_a_registered_name_runs_in_a_sweep_on_threads(tmp_path):
    endure.register_policy(Nearest)
    (tmp_path / "s.toml").write_text(
        'scenario = "paper"\nseeds = 2\niterations = 300\n[grid]\npolicy = ["py-nearest", '
        '"greedy"]\n')
    rows = endure.sweep(tmp_path / "s.toml", jobs=2)
    assert [r["policy"] for r in rows] == ["py-nearest"] * 2 + ["greedy"] * 2
    again = endure.sweep(tmp_path / "s.toml", jobs=1)
    assert [r["world_hash"] for r in rows] == [r["world_hash"] for r in again]


class Gossip(endure.Agent):
    """Fetch the nearest site no heard record claims; charge at the nearest station when low."""

    name = "py-gossip"
    seen_claims = 0

    def act(self, view):
        x, y, _ = view.pose
        if view.carrying >= 0 or view.task != 0:
            if view.task == 1:
                view.claim = view.task_treasure
            return None
        if view.energy_pct < 40:
            d = np.linalg.norm(view.model["stations_m"] - (x, y), axis=1)
            return endure.Command.charge(int(np.argmin(d)))
        others = view.heard_about != view.robot
        claimed = set(view.heard_claim[others & (view.heard_claim >= 0)].tolist())
        Gossip.seen_claims += len(claimed)
        d = np.linalg.norm(view.model["treasures_m"] - (x, y), axis=1)
        for j in np.argsort(d):
            if int(j) not in claimed:
                view.claim, view.bid_utility = int(j), -float(d[j])
                return endure.Command.fetch(int(j))
        return None


def test_a_python_agent_sees_only_its_view_and_hears_claims():
    seen = []

    class Spy(endure.Agent):
        name = "py-agent-spy"

        def act(self, view):
            seen.append(view)

    endure.run(policy=Spy, iterations=3)
    view = seen[-1]
    assert not hasattr(view, "poses") and not hasattr(view, "station_occupant")
    assert len(view.pose) == 3 and view.model["treasures_m"].shape == (5, 2)
    assert sorted({v.robot for v in seen}) == [0, 1, 2, 3, 4]

    a = endure.run(policy=Gossip, iterations=3000, seed=3)
    b = endure.run(policy="py-gossip", iterations=3000, seed=3)
    assert a == b and a["policy"] == "py-gossip"
    assert a["treasures_delivered"] > 0 and a["messages_sent"] > 0
    assert Gossip.seen_claims > 0, "claims travel in the records"


def test_an_agent_instance_is_refused_and_bad_claims_name_the_robot():
    with pytest.raises(TypeError, match="one per robot"):
        endure.run(policy=Gossip(0))

    class BadClaim(endure.Agent):
        name = "py-bad-claim"

        def act(self, view):
            view.claim = 42

    with pytest.raises(ValueError, match="robot 0: claim of treasure site 42"):
        endure.run(policy=BadClaim, iterations=2)
