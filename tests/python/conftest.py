"""Shared fixtures: the CLI binary and source tree the build under test was made from."""

import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("ENDURE_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("ENDURE_CLI", str(SOURCE_DIR / "build" / "bin" / "endure"))


def run_cli(*args, check=True, cwd=None):
    """Runs the endure CLI; returns the CompletedProcess (text)."""
    result = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    if check and result.returncode != 0:
        raise AssertionError(f"endure {' '.join(map(str, args))} failed ({result.returncode}):\n"
                             f"{result.stderr}")
    return result


def cli_json(*args):
    """json.loads of `endure run ... --json`."""
    return json.loads(run_cli("run", *args, "--json").stdout)


def cli_error_lines(*args):
    """The messages `endure` prints for bad input, without their 'endure: error: ' prefix;
    asserts it exits with code 2."""
    result = run_cli(*args, check=False)
    assert result.returncode == 2, result.stderr
    prefix = "endure: error: "
    lines = result.stderr.splitlines()
    assert lines and all(line.startswith(prefix) for line in lines), result.stderr
    return [line[len(prefix):] for line in lines]


@pytest.fixture
def source_dir():
    return SOURCE_DIR
