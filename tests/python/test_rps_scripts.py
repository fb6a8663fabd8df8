"""Robotarium-style scripts (tests/python/rps_scripts/, written in the style of upstream's
examples with only the rps imports naming endure) run to their end and print the final report."""

import os
import pathlib
import subprocess
import sys

import pytest

SCRIPTS = sorted((pathlib.Path(__file__).parent / "rps_scripts").glob("*.py"))


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.stem)
def test_script_runs(script, tmp_path):
    # The scripts run in tmp_path: the package root must not be a relative path.
    path = os.pathsep.join(os.path.abspath(p) for p in sys.path if p)
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=path)
    result = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                            cwd=tmp_path, env=env, timeout=600)
    assert result.returncode == 0, result.stderr
    if script.stem.startswith("v2_"):
        assert "Your simulation took approximately" in result.stdout
        assert ("will run on the Robotarium" in result.stdout or
                "will NOT run on the Robotarium" in result.stdout)
    else:
        assert "##### DEBUG OUTPUT #####" in result.stdout
    assert "Traceback" not in result.stderr
