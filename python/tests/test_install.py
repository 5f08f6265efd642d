"""cmake --install puts the module where Debian's python3 imports it: PREFIX/lib/python3.X/dist-packages."""
import os
import subprocess
import sys

import pytest

BUILD = os.environ.get("VOXSTORE_PYTHON_BUILD_DIR")


@pytest.mark.skipif(not BUILD, reason="VOXSTORE_PYTHON_BUILD_DIR names the module's build folder (set by ctest)")
def test_the_installed_module_imports_from_the_prefix_dist_packages(tmp):
    cmake = os.environ.get("CMAKE_COMMAND", "cmake")
    subprocess.run([cmake, "--install", BUILD, "--prefix", tmp], check=True, capture_output=True)
    site = os.path.join(tmp, "lib", f"python3.{sys.version_info.minor}", "dist-packages")
    # The same folder under /usr/local is on the interpreter's own path.
    assert "/usr/local/lib/python3.%d/dist-packages" % sys.version_info.minor in sys.path
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = site
    done = subprocess.run([sys.executable, "-c", "import voxstore; print(voxstore.__file__); "
                           "print(voxstore.synth('sphere', (4, 4, 4)).shape)"],
                          capture_output=True, text=True, env=env, cwd=tmp)
    assert done.returncode == 0, done.stderr
    path, shape = done.stdout.splitlines()
    assert os.path.dirname(path) == site and shape == "(4, 4, 4)"
