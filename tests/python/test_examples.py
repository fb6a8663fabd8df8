"""Every examples/python/*.py runs to the end, writing only into its temporary folder."""

import os
import subprocess
import sys

import pathlib

import pytest

import endure
from conftest import SOURCE_DIR

# The package root of the endure under test, for the example's own interpreter.
PACKAGE_ROOT = str(pathlib.Path(endure.__file__).resolve().parents[1])

EXAMPLES = sorted((SOURCE_DIR / "examples" / "python").glob("*.py"))


def test_there_are_examples():
    assert len(EXAMPLES) >= 2


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.name)
def test_example_runs(example, tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg", MPLCONFIGDIR=str(tmp_path / "mpl"),
               PYTHONPATH=os.pathsep.join([PACKAGE_ROOT, os.environ.get("PYTHONPATH", "")]))
    result = subprocess.run([sys.executable, str(example), str(tmp_path / "out")],
                            capture_output=True, text=True, cwd=tmp_path, env=env, timeout=600)
    assert result.returncode == 0, result.stderr
    pngs = list((tmp_path / "out").glob("*.png"))
    assert pngs and all(p.stat().st_size > 1000 for p in pngs)
