"""endure.sweep and endure.reproduce: the CLI's runs.csv rows, on threads, a process pool and a
local Dask cluster."""

import concurrent.futures
import csv
import pickle

import pytest

import endure
from endure import _convert, _endure
from conftest import run_cli

SWEEP = """
scenario = "paper"
seeds = 2
iterations = 60

[grid]
policy = ["greedy", "energy-aware"]
comms.comm_range_m = [0.5, 1.0]
"""


@pytest.fixture
def sweep_file(tmp_path):
    path = tmp_path / "sweep.toml"
    path.write_text(SWEEP)
    return path


def cli_rows(csv_path):
    with open(csv_path, newline="") as f:
        table = list(csv.reader(f))
    return [_convert.tidy_row(table[0], row) for row in table[1:]]


@pytest.fixture
def cli_sweep_rows(sweep_file, tmp_path):
    run_cli("sweep", sweep_file, "--out", tmp_path / "out", "--jobs", "2", "--no-figures")
    return cli_rows(tmp_path / "out" / "runs.csv")


def test_sweep_on_threads_equals_cli(sweep_file, cli_sweep_rows):
    rows = endure.sweep(sweep_file, jobs=2)
    assert len(rows) == 8
    assert rows == cli_sweep_rows
    assert isinstance(rows[0]["seed"], int) and isinstance(rows[0]["world_hash"], str)


def test_sweep_on_a_process_pool_equals_cli(sweep_file, cli_sweep_rows):
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        assert endure.sweep(sweep_file, executor=pool) == cli_sweep_rows


def test_units_pickle(sweep_file):
    base_toml, header, parameters, units = _endure.plan_sweep(str(sweep_file))
    unit = (base_toml, header, parameters, units[3])
    assert pickle.loads(pickle.dumps(unit)) == unit
    assert endure.run_unit(pickle.loads(pickle.dumps(unit)))["index"] == 3


@pytest.mark.filterwarnings("ignore::DeprecationWarning")  # tornado, inside distributed
def test_sweep_on_a_local_dask_cluster_equals_cli(sweep_file, cli_sweep_rows, tmp_path):
    distributed = pytest.importorskip("distributed")
    import dask

    with dask.config.set({"temporary-directory": str(tmp_path / "dask")}):
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                      host="127.0.0.1", dashboard_address=None,
                                      local_directory=str(tmp_path / "dask"),
                                      silence_logs=40) as cluster:
            with distributed.Client(cluster) as client:
                rows = endure.sweep(sweep_file, executor=client.get_executor())
    assert rows == cli_sweep_rows


def test_reproduce_equals_cli(tmp_path):
    run_cli("reproduce", "--seeds", "2", "--iterations", "40,30", "--jobs", "2", "--no-figures",
            "--out", tmp_path / "out")
    expected = cli_rows(tmp_path / "out" / "runs.csv")
    assert endure.reproduce(seeds=2, iterations=[40, 30], jobs=2) == expected
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        assert endure.reproduce(seeds=2, iterations=[40, 30], executor=pool) == expected


def test_bad_sweep_raises_input_error(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(SWEEP.replace("comms.comm_range_m", "comms.comm_rnage_m"))
    with pytest.raises(endure.InputError) as info:
        endure.sweep(bad)
    assert "comm_rnage_m" in str(info.value)
    with pytest.raises(endure.InputError):
        endure.reproduce(seeds=0)
