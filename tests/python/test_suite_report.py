"""endure.suite_report: the suite's table from hand-made sweep folders, checked by hand."""
import csv

import pytest

from endure import suite_report

HEADER = suite_report.COLUMNS


def write_runs(folder, rows):
    folder.mkdir(parents=True)
    with open(folder / "runs.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(HEADER)
        for r in rows:
            w.writerow(r)


def row(policy, seed, deaths, value, robots=4, sustainable=4, iterations=10000):
    return [iterations, seed, policy, robots, sustainable, deaths, robots - deaths, value,
            value / 1000.0]


def test_pairs_by_seed_and_flags_deaths_on_a_feasible_scenario(tmp_path):
    # Greedy 10, 20, 30; energy-aware 14, 23, 36: paired differences 4, 3, 6 (mean 4.33, sd 1.53,
    # t(0.975, 2) = 4.303 -> half width 3.80): [0.5, 8.1], wholly above 0.
    write_runs(tmp_path / "a", [row("greedy", 1, 1, 10), row("greedy", 2, 0, 20),
                                row("greedy", 3, 2, 30), row("energy-aware", 1, 0, 14),
                                row("energy-aware", 2, 0, 23), row("energy-aware", 3, 0, 36),
                                row("greedy", 1, 4, 1, iterations=1000)])
    rows = suite_report.scenario_rows("a", suite_report.read_runs(tmp_path / "a"), "greedy")
    assert [r["policy"] for r in rows] == ["greedy", "energy-aware"]
    greedy, ea = rows
    assert greedy["deaths"][0] == pytest.approx(1.0) and greedy["versus"] is None
    mean, low, high, clipped = ea["versus"]
    assert not clipped
    assert mean == pytest.approx(13 / 3)
    assert low == pytest.approx(13 / 3 - 4.302653 * 1.527525 / 3 ** 0.5, abs=1e-4)
    assert high == pytest.approx(13 / 3 + 4.302653 * 1.527525 / 3 ** 0.5, abs=1e-4)
    # Greedy's deaths 1, 0, 2: mean 1, CI 1 -+ 2.48, clipped below at 0.
    assert greedy["deaths"][1] == 0.0 and greedy["deaths"][3]
    assert "| a | 4 | 4 | greedy | 1.0 [0.0, 3.5]* |" in suite_report.render(rows, "greedy", "3")
    assert suite_report.verdict(greedy) == "**deaths**"
    assert suite_report.verdict(ea) == "no deaths"


def test_infeasible_scenarios_are_judged_by_the_sustainable_number(tmp_path):
    write_runs(tmp_path / "crowd", [row("greedy", s, 8, 5, robots=10, sustainable=3)
                                    for s in (1, 2)] +
               [row("energy-aware", s, 6, 9, robots=10, sustainable=3) for s in (1, 2)])
    text = suite_report.report(tmp_path)
    assert "| crowd | 10 | 3 | greedy | 8.0 [8.0, 8.0] | 2.0 [2.0, 2.0] |" in text
    assert "**< sustainable alive**" in text and "≥ sustainable alive" in text
    assert "↑" in text  # energy-aware's 4 more on both seeds


def test_main_writes_the_report_and_refuses_a_folder_without_runs(tmp_path, capsys):
    write_runs(tmp_path / "b", [row("greedy", 1, 0, 10), row("greedy", 2, 0, 12)])
    assert suite_report.main([str(tmp_path)]) == 0
    assert (tmp_path / "report.md").read_text().startswith("Mean [Student-t")
    empty = tmp_path / "empty"
    empty.mkdir()
    assert suite_report.main([str(empty)]) == 2
    assert "no scenario folder with a runs.csv" in capsys.readouterr().err


def test_a_runs_csv_without_the_columns_is_named(tmp_path, capsys):
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "runs.csv").write_text("index,seed\n0,1\n")
    assert suite_report.main([str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "runs.csv" in err and "'iterations'" in err


def test_a_later_folder_replaces_a_policy_of_an_earlier_one(tmp_path):
    write_runs(tmp_path / "old" / "a", [row("greedy", 1, 0, 10), row("greedy", 2, 0, 12),
                                        row("cbaa", 1, 3, 1), row("cbaa", 2, 3, 1)])
    write_runs(tmp_path / "new" / "a", [row("cbaa", 1, 0, 20), row("cbaa", 2, 0, 22)])
    text = suite_report.report([tmp_path / "old", tmp_path / "new"])
    assert "| a | 4 | 4 | cbaa | 0.0 [0.0, 0.0] |" in text
    assert "| a | 4 | 4 | greedy | 0.0 [0.0, 0.0] |" in text
    assert "10.0 [10.0, 10.0] ↑" in text
    assert suite_report.main([str(tmp_path / "old"), str(tmp_path / "new")]) == 0
    assert (tmp_path / "new" / "report.md").is_file()
