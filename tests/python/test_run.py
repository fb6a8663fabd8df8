"""endure.run and endure.Scenario against the CLI: same inputs, same JSON, same errors."""

import pathlib

import pytest

import endure
from conftest import SOURCE_DIR, cli_error_lines, cli_json, run_cli

OBSTACLES = SOURCE_DIR / "scenarios" / "obstacles.toml"


def test_import_and_help():
    assert endure.__version__ == cli_json("--iterations", "0")["version"]
    doc = endure.Simulation.__doc__
    for word in ("poses", "energy_pct", "metrics()", "record_every", "3 x N"):
        assert word in doc
    assert "with_overrides" in endure.Scenario.__doc__
    assert issubclass(endure.InputError, ValueError)
    assert "idle" in endure.ROBOT_STATES and "dead" in endure.ROBOT_STATES


def test_run_default_equals_cli():
    assert endure.run(iterations=300) == cli_json("--policy", "energy-aware", "--seed", "1",
                                                  "--iterations", "300")


@pytest.mark.parametrize("policy", ["greedy", "cbaa", "centralized", "energy-aware"])
def test_run_each_policy_with_file_and_overrides_equals_cli(policy):
    ours = endure.run(OBSTACLES, policy=policy, seed=4, iterations=200,
                      overrides={"robots.count": 6, "comms.comm_range_m": 1.5})
    theirs = cli_json(OBSTACLES, "--set", "robots.count=6", "--set", "comms.comm_range_m=1.5",
                      "--policy", policy, "--seed", "4", "--iterations", "200")
    assert ours == theirs
    assert ours["policy"] == policy


def test_run_none_keeps_the_scenarios_policy_and_seed():
    assert endure.run(policy=None, seed=None, iterations=100) == cli_json("--iterations", "100")


def test_run_with_scenario_object_equals_run_with_path_and_overrides():
    scenario = endure.Scenario.load(OBSTACLES).with_overrides({"robots.count": 6})
    assert endure.run(scenario, iterations=150) == endure.run(
        str(OBSTACLES), iterations=150, overrides=["robots.count=6"])


def test_scenario_paper_and_toml_round_trip():
    paper = endure.Scenario.paper()
    assert paper == endure.Scenario.load(SOURCE_DIR / "scenarios" / "paper.toml")
    again = endure.Scenario.from_toml(paper.to_toml())
    assert again == paper and again.hash == paper.hash
    assert paper.robot_count == 5 and paper.name == "paper"


def test_with_overrides_takes_python_values_as_set_does(tmp_path):
    scenario = endure.Scenario.paper().with_overrides({
        "robots.count": 7,
        "policy.deadlock_avoidance": False,
        "comms.comm_range_m": 0.75,
        "policy.name": "greedy",
        "sites.treasures[1].value": 4,
    })
    same = endure.Scenario.paper().with_overrides([
        "robots.count=7", "policy.deadlock_avoidance=false", "comms.comm_range_m=0.75",
        'policy.name="greedy"', "sites.treasures[1].value=4"])
    assert scenario == same
    assert scenario.robot_count == 7 and scenario.policy == "greedy"
    # The CLI agrees on the scenario it builds from the same --set arguments.
    cli = cli_json("--set", "robots.count=7", "--set", "policy.deadlock_avoidance=false",
                   "--set", "comms.comm_range_m=0.75", "--set", "sites.treasures[1].value=4",
                   "--policy", "greedy", "--seed", "1", "--iterations", "0")
    assert endure.run(scenario, policy="greedy", iterations=0) == cli


def test_lists_and_tables_become_toml():
    base = endure.Scenario.paper()
    position = base.with_overrides({"sites.stations[0].position_m": [0.1, -0.2]})
    assert position == base.with_overrides(["sites.stations[0].position_m=[0.1, -0.2]"])
    with pytest.raises(TypeError):
        base.with_overrides({"robots.count": object()})


def expect_cli_error(python_call, *cli_args):
    lines = cli_error_lines(*cli_args)
    with pytest.raises(endure.InputError) as info:
        python_call()
    assert str(info.value).splitlines() == lines
    assert [": ".join(part for part in p if part) for p in info.value.problems] == lines
    return info.value


def test_unknown_key_raises_the_clis_message():
    error = expect_cli_error(lambda: endure.run(overrides={"robots.cuont": 3}),
                             "run", "--set", "robots.cuont=3")
    assert "robots.cuont" in str(error)


def test_invalid_value_raises_the_clis_message():
    expect_cli_error(lambda: endure.run(overrides={"robots.count": -2}),
                     "run", "--set", "robots.count=-2")


def test_missing_file_raises_the_clis_message(tmp_path):
    missing = tmp_path / "nope.toml"
    expect_cli_error(lambda: endure.run(missing), "run", missing)
    expect_cli_error(lambda: endure.Scenario.load(missing), "run", missing)


def test_malformed_file_raises_the_clis_message(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[robots\ncount = 3\n")
    error = expect_cli_error(lambda: endure.run(bad), "run", bad)
    assert str(bad) in str(error)


def test_unknown_policy_raises_the_clis_message():
    expect_cli_error(lambda: endure.run(policy="nonsense", iterations=1),
                     "run", "--policy", "nonsense", "--seed", "1", "--iterations", "1")


def test_bad_arguments_raise_python_errors_not_crashes():
    with pytest.raises(endure.InputError):
        endure.run(seed=-1)
    with pytest.raises(endure.InputError):
        endure.run(iterations=2.5)
    with pytest.raises(TypeError):
        endure.run(scenario=42)
    with pytest.raises(TypeError):
        endure.run(overrides="robots.count=3")


def test_errors_inside_the_core_become_python_exceptions(tmp_path):
    # A file that is not a recording, and a path whose folder does not exist.
    junk = tmp_path / "junk.bin"
    junk.write_bytes(b"not a recording at all")
    with pytest.raises(endure.InputError) as info:
        endure.read_recording(junk)
    assert str(junk) in str(info.value)
    sim = endure.Simulation(record_every=1)
    sim.step()
    with pytest.raises(Exception) as info:
        sim.write_recording(tmp_path / "no" / "such" / "dir" / "r.bin")
    assert "r.bin" in str(info.value)
