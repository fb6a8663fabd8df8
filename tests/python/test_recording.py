"""endure.read_recording on recordings written by the CLI and by Simulation."""

import numpy as np
import pytest

import endure
from conftest import run_cli


def test_simulation_recording_reads_back(tmp_path):
    sim = endure.Simulation(policy="greedy", record_every=5)
    sim.step(100)
    path = tmp_path / "run.bin"
    sim.write_recording(path)
    rec = endure.read_recording(path)
    assert rec.iteration.tolist() == [1] + list(range(5, 101, 5))
    assert rec.poses.shape == (21, 3, 5)
    # Poses and energy are stored as float32.
    np.testing.assert_allclose(rec.poses[-1], sim.poses, rtol=0, atol=1e-6)
    np.testing.assert_allclose(rec.energy_pct[-1], sim.energy_pct, rtol=1e-6)
    assert np.array_equal(rec.state[-1], sim.state)
    assert np.array_equal(rec.alive[-1], sim.alive)
    assert np.array_equal(rec.carrying[-1], sim.carrying)
    assert rec.meta["policy"] == "greedy" and rec.meta["seed"] == 1
    assert rec.treasure_value_delivered[-1] == sim.treasure_value_delivered


def test_cli_recording_columns_and_events(tmp_path):
    path = tmp_path / "cli.bin"
    run_cli("run", "--policy", "greedy", "--iterations", "900", "--record", path)
    summary = endure.run(policy="greedy", iterations=900)
    rec = endure.read_recording(path)
    assert rec.frame_count == 900 and rec.robot_count == 5
    assert rec.time_s[-1] == pytest.approx(900 * rec.meta["dt_s"])
    deliveries = [e for e in rec.events if e["kind"] == "delivery"]
    assert len(deliveries) == summary["treasures_delivered"] == rec.treasures_delivered[-1]
    assert sum(e["value"] for e in deliveries) == pytest.approx(rec.treasure_value_delivered[-1])
    assert rec.treasure_available.shape == (900, len(rec.meta["treasures_m"]))
    assert len(rec.edges) == 900 and all(e.shape[1] == 2 for e in rec.edges)
    assert len(rec.stations[0]) == len(rec.meta["stations_m"])
    assert "900 frames" in repr(rec)


def test_to_dataframe(tmp_path):
    pd = pytest.importorskip("pandas")
    sim = endure.Simulation(record_every=10)
    sim.step(50)
    sim.write_recording(tmp_path / "r.bin")
    rec = endure.read_recording(tmp_path / "r.bin")
    df = rec.to_dataframe()
    assert isinstance(df, pd.DataFrame)
    assert len(df) == rec.frame_count * rec.robot_count
    assert set(df["state"]) <= set(endure.ROBOT_STATES)
