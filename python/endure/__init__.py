"""endure: energy-aware task allocation for persistent multi-robot missions.

The C++ simulator (Robotarium kinematics, barrier certificates, the paper's policies) behind a
Python API; docs/python.md is the guide.

    run(scenario=None, policy="energy-aware", seed=1, iterations=None, overrides={})
        one run; the dict `endure run --json` prints
    Scenario.load(path) / .paper() / .from_toml(text), .with_overrides({...}), .to_toml()
    Simulation(scenario, policy, seed): step(n), numpy views of poses, energy_pct, state, ...
    read_recording(path): a recording's columns as numpy arrays over frames
    sweep(path, executor=None) / reproduce(...): tidy rows, as in the CLI's runs.csv
    InputError: bad input (a ValueError), with the CLI's message
"""

import json

from . import _convert, _policy
from ._policy import Agent, AgentView, Command, Commands, Policy, World, register_policy
from ._endure import ROBOT_STATES, InputError, Scenario, __version__
from . import _endure
from ._recording import Recording, read_recording
from ._sweep import reproduce, run_unit, sweep

__all__ = [
    "Agent",
    "AgentView",
    "Command",
    "Commands",
    "Policy",
    "World",
    "register_policy",
    "ROBOT_STATES",
    "InputError",
    "Recording",
    "Scenario",
    "Simulation",
    "__version__",
    "read_recording",
    "reproduce",
    "run",
    "run_unit",
    "sweep",
]


def run(scenario=None, policy="energy-aware", seed=1, iterations=None, overrides={}):
    """Runs one simulation and returns its summary: the dict `endure run --json` prints.

    scenario: None (the embedded paper scenario), a path to a scenario TOML file, or an
        endure.Scenario.
    policy: "energy-aware", "greedy", "cbaa", "centralized" or another name in the policy
        table, an endure.Policy subclass or instance (a policy written in Python); None keeps
        the scenario's policy.name.
    seed: a whole number; None keeps the scenario's seed.
    iterations: iterations of 0.033 s; None keeps the scenario's.
    overrides: {key: value} (or ["key=value", ...]) applied first, as `--set` does.

    The same call as `endure run [FILE] --set k=v ... --policy P --seed S --iterations N
    --json`, and the same result key for key (json.loads of the CLI's output). Bad input raises
    endure.InputError with the CLI's message.
    """
    with _policy.policy_for_run(policy) as name:
        text = _endure.run_json(
            _convert.scenario_argument(scenario),
            name or "",
            _convert.whole_number("seed", seed),
            _convert.whole_number("iterations", iterations),
            overrides,
        )
    return json.loads(text)


class Simulation(_endure.Simulation):
    """One run of a scenario, stepped from Python (see also endure.run).

    Simulation(scenario=None, policy="energy-aware", seed=1, overrides={}, record_every=None)
    builds the scenario `endure.run` would for the same arguments; policy None or seed None
    keep the scenario's own.

    step(n=1) advances n iterations of 0.033 s; `iteration` and `time_s` say how far it is.

    Per-robot columns are read-only numpy views of the simulator's memory (no copies): they
    change in place with every step, so copy one (np.array(sim.poses)) to keep it.
      poses       3 x N float64: x (m), y (m), theta (rad), the Robotarium's get_poses() layout
                  (a strided view: rows are 8 bytes apart, robots 24)
      energy_pct  battery (% of capacity), float64
      state       uint8 index into endure.ROBOT_STATES
      task        uint8 task kind: 0 none, 1 treasure, 2 charge
      task_treasure, task_station, carrying   int32, -1 for none
      alive       bool
      distance_m  distance travelled (m), float64

    metrics() is the summary dict of the run so far, folded as endure.run() folds it: stepped
    to its scenario's iterations, it equals endure.run() of the same scenario, policy and seed,
    key for key (the scenario hash names the iterations too). With record_every=k every k-th iteration is recorded; write_recording(path)
    saves the recording for `endure view` / `endure render` / endure.read_recording().
    """

    def __init__(self, scenario=None, policy="energy-aware", seed=1, overrides={},
                 record_every=None):
        """See help(endure.Simulation)."""
        with _policy.policy_for_run(policy) as name:
            super().__init__(
                _convert.scenario_argument(scenario),
                name or "",
                _convert.whole_number("seed", seed),
                overrides,
                _convert.whole_number("record_every", record_every, none_means=0),
            )

    def metrics(self):
        """The summary of the run so far: the dict endure.run() returns for this many
        iterations (and `endure run --json` prints)."""
        return json.loads(self.metrics_json())

    def __repr__(self):
        return (f"<endure.Simulation of {self.robot_count} robots at iteration "
                f"{self.iteration} ({self.time_s:.3f} s)>")
