"""`cmake --install` puts a working package where the interpreter looks: dist-packages (or
site-packages) under the prefix, here a temporary one."""

import os
import shutil
import subprocess
import sys
import sysconfig

import pytest


@pytest.mark.skipif(not os.environ.get("ENDURE_BUILD_DIR") or not shutil.which("cmake"),
                    reason="needs the build folder (ENDURE_BUILD_DIR, set by ctest) and cmake")
def test_cmake_install_into_a_prefix(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", os.environ["ENDURE_BUILD_DIR"], "--prefix", str(prefix)],
                   check=True, capture_output=True)
    site = sysconfig.get_paths()["platlib"].split(os.sep)[-1]  # dist-packages on Debian
    version = f"python{sys.version_info.major}.{sys.version_info.minor}"
    package_root = prefix / "lib" / version / site
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(package_root)
    result = subprocess.run(
        [sys.executable, "-c", "import endure; print(endure.__file__); "
         "print(endure.run(iterations=5)['policy']); "
         "import endure.rps.robotarium, endure.rps.patch_creation.gternal_patch as g; "
         "import endure.rps_v1.utilities.barrier_certificates as b; "
         "print(g.__file__); print(b.__file__)"],
        capture_output=True, text=True, env=env, cwd=tmp_path, check=True)
    installed_file, policy, patch_file, barrier_file = result.stdout.split()
    assert installed_file.startswith(str(package_root))
    assert policy == "energy-aware"
    # The Robotarium drop-ins keep their folders.
    assert patch_file == str(package_root / "endure" / "rps" / "patch_creation" / "gternal_patch.py")
    assert barrier_file == str(package_root / "endure" / "rps_v1" / "utilities" /
                               "barrier_certificates.py")
