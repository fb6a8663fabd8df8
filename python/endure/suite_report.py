"""The public scenario suite's report: one table over every scenario's sweep folder.

`scripts/suite OUT` runs experiments/suite.toml on each scenario of scenarios/suite/ into
OUT/<scenario>/; this reads their runs.csv and writes OUT/report.md: per scenario and policy the
mean deaths, robots alive at the end and treasure value with Student-t 95% CIs over the seeds,
the value as a fraction of `endure analyze`'s bound, and each policy's value against greedy's,
paired by seed. A scenario is feasible when it can sustain its whole team (sustainable_robots).

    python3 -m endure.suite_report OUT [OUT ...] [--baseline greedy]
"""

import argparse
import collections
import csv
import pathlib
import sys

from . import _endure
from .plot import _write_atomically

CONFIDENCE = 0.95
COLUMNS = ["iterations", "seed", "policy", "robots", "sustainable_robots", "deaths",
           "alive_robots_end", "treasure_value_delivered", "value_fraction_of_bound"]
POLICY_ORDER = ["greedy", "energy-aware", "cbaa", "centralized", "booking"]


def read_runs(folder):
    """{policy: {seed: row}} of one sweep folder's runs.csv (the longest run length only)."""
    path = pathlib.Path(folder) / "runs.csv"
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise ValueError(f"{path}: no column {missing[0]!r} (not a sweep's runs.csv?)")
        rows = list(reader)
    if not rows:
        return {}
    longest = max(int(r["iterations"]) for r in rows)
    out = collections.defaultdict(dict)
    for r in rows:
        if int(r["iterations"]) == longest:
            out[r["policy"]][int(r["seed"])] = r
    return out


def _ci(values, low=None, high=None):
    """(mean, CI low, CI high, clipped): the interval clipped to the metric's range [low, high]."""
    e = _endure.estimate([float(v) for v in values], CONFIDENCE)
    ci_low, ci_high = e["ci_low"], e["ci_high"]
    clipped = (low is not None and ci_low < low) or (high is not None and ci_high > high)
    if low is not None:
        ci_low = max(ci_low, low)
    if high is not None:
        ci_high = min(ci_high, high)
    return e["mean"], ci_low, ci_high, clipped


def _fmt(mean, low, high, clipped=False, digits=1):
    return f"{mean:.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]" + ("*" if clipped else "")


def scenario_rows(name, runs, baseline):
    """The report's rows for one scenario: a dict per policy, in POLICY_ORDER then by name."""
    policies = sorted(runs, key=lambda p: (POLICY_ORDER.index(p) if p in POLICY_ORDER else 99, p))
    rows = []
    for policy in policies:
        by_seed = runs[policy]
        seeds = sorted(by_seed)
        first = by_seed[seeds[0]]
        robots = int(first["robots"])
        sustainable = int(first["sustainable_robots"])
        row = {
            "scenario": name, "policy": policy, "n": len(seeds), "robots": robots,
            "sustainable": sustainable, "feasible": sustainable >= robots,
            "deaths": _ci([by_seed[s]["deaths"] for s in seeds], 0, robots),
            "alive": _ci([by_seed[s]["alive_robots_end"] for s in seeds], 0, robots),
            "value": _ci([by_seed[s]["treasure_value_delivered"] for s in seeds], 0),
            "fraction": _ci([by_seed[s]["value_fraction_of_bound"] for s in seeds], 0, 1),
            "versus": None,
        }
        base = runs.get(baseline)
        if base is not None and policy != baseline:
            paired = [s for s in seeds if s in base]
            if len(paired) >= 2:
                row["versus"] = _ci([float(by_seed[s]["treasure_value_delivered"]) -
                                     float(base[s]["treasure_value_delivered"]) for s in paired])
        rows.append(row)
    return rows


def verdict(row):
    """The energy-aware targets of the suite, for one row: deaths on a feasible scenario, alive
    robots against the sustainable number on an infeasible one."""
    if row["feasible"]:
        return "no deaths" if row["deaths"][0] == 0 else "**deaths**"
    return ("≥ sustainable alive" if row["alive"][0] >= row["sustainable"]
            else "**< sustainable alive**")


def render(rows, baseline, n_note):
    lines = [
        "| scenario | robots | sustainable | policy | deaths | alive at end | value | "
        f"fraction of bound | value - {baseline} (paired) | |",
        "|---|---:|---:|---|---:|---:|---:|---:|---:|---|",
    ]
    for r in rows:
        versus = _fmt(*r["versus"]) if r["versus"] else ""
        if r["versus"] and r["versus"][1] > 0:
            versus += " ↑"
        elif r["versus"] and r["versus"][2] < 0:
            versus += " ↓"
        lines.append(
            f"| {r['scenario']} | {r['robots']} | {r['sustainable']} | {r['policy']} | "
            f"{_fmt(*r['deaths'])} | {_fmt(*r['alive'])} | {_fmt(*r['value'], digits=0)} | "
            f"{_fmt(*r['fraction'], digits=3)} | {versus} | {verdict(r)} |")
    head = (f"Mean [Student-t 95% CI of the mean] over {n_note} seeds per cell. ↑ / ↓: the paired "
            f"95% CI of the value difference against {baseline} lies wholly above / below 0. "
            "The last column: on a feasible scenario (sustainable = robots), whether any robot "
            "died on any seed; on an infeasible one, whether the mean alive at the end reaches "
            "the sustainable number. *: the interval is clipped to the metric's range.")
    return head + "\n\n" + "\n".join(lines) + "\n"


def report(outs, baseline="greedy"):
    """The markdown report of every scenario folder below the folders `outs` (one, or a list)
    that holds a runs.csv. A policy found for a scenario in a later folder replaces it from an
    earlier one (to rerun some policies or scenarios with a newer binary)."""
    if isinstance(outs, (str, pathlib.Path)):
        outs = [outs]
    merged = collections.defaultdict(dict)
    for out in outs:
        for folder in sorted(p for p in pathlib.Path(out).iterdir() if (p / "runs.csv").is_file()):
            merged[folder.name].update(read_runs(folder))
    if not merged:
        raise ValueError(f"{', '.join(map(str, outs))}: no scenario folder with a runs.csv")
    rows = []
    for name in sorted(merged):
        rows += scenario_rows(name, merged[name], baseline)
    counts = sorted({r["n"] for r in rows})
    n_note = str(counts[0]) if len(counts) == 1 else f"{counts[0]}-{counts[-1]}"
    return render(rows, baseline, n_note)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m endure.suite_report",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("out", nargs="+",
                        help="the folder scripts/suite wrote (one sweep folder per scenario); "
                        "with several, a later one's policies replace an earlier one's")
    parser.add_argument("--baseline", default="greedy", help="the policy others are paired with")
    args = parser.parse_args(argv)
    try:
        text = report(args.out, args.baseline)
    except (OSError, ValueError) as e:
        print(f"endure.suite_report: error: {e}", file=sys.stderr)
        return 2
    path = pathlib.Path(args.out[-1]) / "report.md"
    _write_atomically(path, text.encode())
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
