"""endure.Simulation: stepping, zero-copy read-only views, metrics equal to endure.run."""

import gc
import os
import signal
import threading

import numpy as np
import pytest

import endure


def test_metrics_equal_run_at_the_same_iteration():
    scenario = endure.Scenario.paper().with_overrides({"iterations": 250})
    for policy in ("greedy", "energy-aware"):
        sim = endure.Simulation(scenario, policy, 3)
        sim.step(100)
        sim.step()
        sim.step(149)
        assert sim.iteration == 250
        assert sim.metrics() == endure.run(scenario, policy, 3)


def test_metrics_equal_run_with_overrides_and_path(source_dir):
    path = source_dir / "scenarios" / "obstacles.toml"
    overrides = {"robots.count": 6, "iterations": 120}
    sim = endure.Simulation(path, "cbaa", 2, overrides=overrides)
    sim.step(120)
    assert sim.metrics() == endure.run(path, "cbaa", 2, overrides=overrides)


def test_views_are_read_only_and_share_the_simulators_memory():
    sim = endure.Simulation()
    poses = sim.poses
    assert poses.shape == (3, 5) and poses.dtype == np.float64
    assert poses.strides == (8, 24)  # rows x, y, theta of packed (x, y, theta) poses
    assert not poses.flags.writeable and not poses.flags.owndata
    with pytest.raises(ValueError):
        poses[0, 0] = 1.0
    before = np.array(poses)
    energy = sim.energy_pct
    sim.step(30)
    # The same arrays now show the new state: they are views, not copies.
    assert not np.array_equal(poses, before)
    assert np.array_equal(poses, sim.poses)
    assert np.shares_memory(poses, sim.poses) and np.shares_memory(energy, sim.energy_pct)
    assert (energy < 100.0).all()


def test_views_match_the_columns_they_describe():
    sim = endure.Simulation(policy="greedy")
    sim.step(200)
    n = sim.robot_count
    for name, dtype in [("energy_pct", np.float64), ("state", np.uint8), ("task", np.uint8),
                        ("task_treasure", np.int32), ("task_station", np.int32),
                        ("carrying", np.int32), ("alive", np.bool_), ("distance_m", np.float64)]:
        column = getattr(sim, name)
        assert column.shape == (n,) and column.dtype == dtype, name
        assert not column.flags.writeable, name
    assert set(sim.task.tolist()) <= {0, 1, 2}
    assert (sim.task_treasure[sim.task == 1] >= 0).all()
    assert (sim.task_treasure[sim.task != 1] == -1).all()
    assert (sim.state < len(endure.ROBOT_STATES)).all()
    dead = endure.ROBOT_STATES.index("dead")
    assert np.array_equal(sim.alive, sim.state != dead)
    assert (sim.distance_m > 0).all()


def test_views_keep_the_simulation_alive():
    sim = endure.Simulation()
    sim.step(10)
    poses = sim.poses
    expected = np.array(poses)
    del sim
    gc.collect()
    assert np.array_equal(poses, expected)


def test_time_and_repr():
    sim = endure.Simulation()
    sim.step(10)
    assert sim.time_s == pytest.approx(0.33)
    assert "iteration 10" in repr(sim)
    assert sim.scenario.seed == 1 and sim.scenario.policy == "energy-aware"


def test_ctrl_c_stops_a_long_step_after_a_whole_iteration():
    sim = endure.Simulation()
    timer = threading.Timer(0.2, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sim.step(10**12)  # years of CPU time: only the interrupt ends it
    finally:
        timer.cancel()
    stopped_at = sim.iteration
    assert 0 < stopped_at < 10**12
    sim.step()
    assert sim.iteration == stopped_at + 1
