"""endure plot / endure.plot: figures of sweep and reproduce folders from their runs.csv."""

import csv
import math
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
    result = run_cli("plot", folder)
    assert "figures" in result.stdout
    figures = folder / "figures"
    for metric in endure._endure.SWEEP_PLOT_METRICS:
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
    code = ("import sys; sys.modules['matplotlib'] = None\n"
            "import endure.plot\n"
            f"sys.exit(endure.plot.main([{str(folder)!r}]))\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert len([l for l in result.stdout.splitlines() if "matplotlib is not installed" in l]) == 1
    written = sorted(p.suffix for p in (folder / "figures").iterdir())
    assert set(written) == {".csv"}


def test_bad_folder_is_an_input_error(tmp_path):
    result = run_cli("plot", tmp_path / "nothing", check=False)
    assert result.returncode == 2
    assert result.stderr.startswith("endure: error: ") and "runs.csv" in result.stderr
