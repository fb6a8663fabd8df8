"""endure plot / endure.plot: figures of sweep and reproduce folders from their runs.csv."""

import csv
import math
import os
import subprocess
import sys

import pytest

import endure.plot
from conftest import run_cli

NUMERIC_SWEEP = """
scenario = "paper"
seeds = 3
iterations = 60

[grid]
policy = ["greedy", "energy-aware"]
comms.comm_range_m = [0.5, 1.0, 2.0]
"""

LIST_SWEEP = """
scenario = "paper"
seeds = 2
iterations = [40, 50]

[[runs]]
name = "full"
policy = "energy-aware"

[[runs]]
name = "no-planner"
policy = "energy-aware"
"policy.recharge_planner" = false

[[runs]]
name = "greedy"
policy = "greedy"
"""


def sweep_folder(tmp_path, text):
    (tmp_path / "sweep.toml").write_text(text)
    run_cli("sweep", tmp_path / "sweep.toml", "--out", tmp_path / "out", "--jobs", "2")
    return tmp_path / "out"


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_numeric_key_gives_a_line_per_policy_with_bounded_bands(tmp_path):
    folder = sweep_folder(tmp_path, NUMERIC_SWEEP)
    figures = folder / "plots"
    drawn_by_sweep = sorted(p.name for p in figures.iterdir())
    result = run_cli("plot", folder)
    assert f"in {figures}" in result.stdout
    assert sorted(p.name for p in figures.iterdir()) == drawn_by_sweep
    for metric in endure.plot.SWEEP_METRICS:
        assert (figures / f"{metric}.png").stat().st_size > 1000
        assert (figures / f"{metric}.svg").read_text().lstrip().startswith("<?xml")
    data = endure.plot.figure_data(endure.plot.read_runs(folder), "treasures_delivered")
    assert data["kind"] == "line" and data["x_key"] == "comms.comm_range_m"
    assert {p["series"] for p in data["points"]} == {"greedy", "energy-aware"}
    assert sorted({p["x"] for p in data["points"]}) == [0.5, 1.0, 2.0]
    assert all(p["n"] == 3 for p in data["points"])
    # Confidence bands never leave the metric's range (counts are >= 0).
    rows = read_csv(figures / "treasures_delivered.csv")
    assert len(rows) == 6 and all(float(r["ci_low"]) >= 0 for r in rows)


def test_no_numeric_key_gives_grouped_bars_per_run_length(tmp_path):
    folder = sweep_folder(tmp_path, LIST_SWEEP)
    out = tmp_path / "figs"
    run_cli("plot", folder, "--out", out, "--metric", "distance_m")
    assert sorted(p.name for p in out.iterdir()) == [
        "distance_m.csv", "distance_m_40.png", "distance_m_40.svg", "distance_m_50.png",
        "distance_m_50.svg"]
    data = endure.plot.figure_data(endure.plot.read_runs(folder), "distance_m")
    assert data["kind"] == "bars"
    assert {p["series"] for p in data["points"]} == {"energy-aware", "greedy"}


def test_units_in_axis_titles():
    assert endure.plot.axis_title("wait_for_charger_s") == "wait for charger (s)"
    assert endure.plot.axis_title("comms.comm_range_m") == "comm range (m)"
    assert endure.plot.axis_title("treasure_value_delivered") == "treasure value delivered (value)"
    assert endure.plot.axis_title("energy_end_pct") == "energy end (%)"
    assert endure.plot.axis_title("treasures_delivered") == "treasures delivered (count)"


def test_without_matplotlib_it_says_so_and_writes_the_data(tmp_path):
    folder = sweep_folder(tmp_path, NUMERIC_SWEEP)
    out = tmp_path / "numbers"
    code = ("import sys; sys.modules['matplotlib'] = None\n"
            "import endure.plot\n"
            f"sys.exit(endure.plot.main([{str(folder)!r}, '--out', {str(out)!r}]))\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert len([l for l in result.stdout.splitlines() if "matplotlib is not installed" in l]) == 1
    written = sorted(p.suffix for p in out.iterdir())
    assert set(written) == {".csv"}


def test_bad_folder_is_an_input_error(tmp_path):
    result = run_cli("plot", tmp_path / "nothing", check=False)
    assert result.returncode == 2
    assert result.stderr.startswith("endure: error: ") and "runs.csv" in result.stderr


def test_reproduce_draws_the_indices_per_run_length_and_each_configurations_battery(tmp_path):
    out = tmp_path / "out"
    run_cli("reproduce", "--seeds", "2", "--iterations", "60,80", "--jobs", "2", "--out", out)
    plots = out / "plots"
    for metric in endure._endure.PAPER_INDEX_METRICS:
        for n in (60, 80):
            assert (plots / f"{metric}_{n}.png").stat().st_size > 1000
            assert (plots / f"{metric}_{n}.svg").exists()
    traces = sorted(out.glob("battery_*.csv"))
    assert traces, "reproduce writes a battery trace per configuration"
    for trace in traces:
        time_s, energy_pct, min_energy_pct = endure.plot.read_battery_csv(trace)
        assert len(time_s) == 80 // 10 + 1 and time_s[0] == 0.0
        assert len(energy_pct) == 5 and all(e[-1] < e[0] for e in energy_pct)
        assert min_energy_pct > 0
        assert (plots / f"{trace.stem}.png").stat().st_size > 1000
        assert (plots / f"{trace.stem}.svg").exists()


def test_a_recording_gives_its_battery_figure(tmp_path):
    rec = tmp_path / "run.bin"
    run_cli("run", "--iterations", "100", "--record", rec)
    result = run_cli("plot", rec, "--out", tmp_path / "figs")
    assert "2 figures and 1 data files" in result.stdout
    time_s, energy_pct, _ = endure.plot.read_battery_csv(tmp_path / "figs" / "run_battery.csv")
    recording = endure.read_recording(rec)
    assert len(time_s) == recording.frame_count and len(energy_pct) == recording.robot_count
    assert (tmp_path / "figs" / "run_battery.png").stat().st_size > 1000
    assert run_cli("plot", rec, "--metric", "distance_m", check=False).returncode == 2


def test_figures_write_through_a_link_and_never_replace_it(tmp_path):
    target = tmp_path / "elsewhere.csv"
    target.write_text("old")
    link = tmp_path / "figs" / "run_battery.csv"
    link.parent.mkdir()
    link.symlink_to(target)
    rec = tmp_path / "run.bin"
    run_cli("run", "--iterations", "20", "--record", rec)
    run_cli("plot", rec, "--out", link.parent)
    assert link.is_symlink()
    assert target.read_text().startswith("time_s,min_energy_pct")


@pytest.mark.skipif(os.geteuid() != 0, reason="making a device node needs root")
def test_a_full_device_gives_a_no_space_error_and_stays_a_device(tmp_path):
    figs = tmp_path / "figs"
    figs.mkdir()
    full = figs / "run_battery.csv"
    os.mknod(full, 0o600 | 0o020000, os.makedev(1, 7))  # /dev/full's numbers, in our folder
    rec = tmp_path / "run.bin"
    run_cli("run", "--iterations", "20", "--record", rec)
    result = run_cli("plot", rec, "--out", figs, check=False)
    assert result.returncode == 1
    assert f"{full}: cannot write: No space left on device" in result.stderr
    assert os.path.exists(full) and not full.is_file()


def test_no_figures_leaves_the_drawing_for_later(tmp_path):
    (tmp_path / "sweep.toml").write_text(NUMERIC_SWEEP.replace("seeds = 3", "seeds = 1"))
    run_cli("sweep", tmp_path / "sweep.toml", "--out", tmp_path / "out", "--no-figures")
    assert (tmp_path / "out" / "runs.csv").exists()
    assert not (tmp_path / "out" / "plots").exists()
