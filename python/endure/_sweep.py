"""Sweeps and the paper's reproduction from Python, on this process's threads or on any
concurrent.futures.Executor (a process pool, a Dask cluster's client.get_executor()).

A unit of work is a plain tuple that pickles: (base scenario TOML, runs.csv header, parameter
keys, (index, configuration, overrides, seed, iterations)). run_unit() turns one into the row the CLI writes
to runs.csv for that run, as a dict of Python values.
"""

import os

from . import _convert, _endure


def run_unit(unit):
    """Runs one unit of work and returns its row (a dict, runs.csv's columns in order)."""
    base_toml, header, parameters, spec = unit
    return _convert.tidy_row(header, _endure.run_unit(base_toml, header, parameters, tuple(spec)))


def _run_plan(plan, executor, jobs):
    base_toml, header, parameters, units = plan
    if executor is None:
        return [_convert.tidy_row(header, fields)
                for fields in _endure.run_units(base_toml, header, parameters, units, jobs)]
    # Executor.map keeps the order of its inputs, so rows come in index order.
    return list(executor.map(run_unit, [(base_toml, header, parameters, u) for u in units]))


def sweep(path, executor=None, jobs=0):
    """Runs every run of the sweep file at `path` (experiments/*.toml) and returns the rows of
    the CLI's runs.csv (`endure sweep PATH --out DIR`), one dict per run in index order, with
    numbers as numbers and empty cells as None.

    executor: None runs them on `jobs` threads of this process (0: all cores); any
    concurrent.futures.Executor runs one unit per task instead (see run_unit).
    Bad input raises endure.InputError before anything runs. Writes no files.
    """
    return _run_plan(_endure.plan_sweep(os.fspath(path)), executor, jobs)


def reproduce(seeds=30, iterations=(1000, 10000), scenario=None, overrides={}, executor=None,
              jobs=0):
    """The runs of `endure reproduce [SCENARIO] --set ... --seeds SEEDS --iterations A,B`: the
    paper's five configurations x seeds 1..SEEDS x each run length. Returns the rows of its
    runs.csv as dicts, in index order; executor and jobs as for sweep()."""
    seeds = _convert.whole_number("seeds", seeds)
    if seeds < 1:
        raise _convert.input_error("seeds", "expected at least 1")
    lengths = [_convert.whole_number("iterations", n) for n in iterations]
    if not lengths or min(lengths) < 1:
        raise _convert.input_error("iterations", "expected one or more run lengths >= 1")
    plan = _endure.plan_reproduce(_convert.scenario_argument(scenario), overrides, seeds, lengths)
    return _run_plan(plan, executor, jobs)
