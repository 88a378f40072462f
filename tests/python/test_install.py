# `cmake --install` puts an importable package into site-packages (here under a DESTDIR).
import os
import subprocess
import sys

import pytest


def test_cmake_install_puts_an_importable_package(tmp_path):
    build = os.environ.get("SYNCSEG_BUILD_DIR")
    site = os.environ.get("SYNCSEG_PYTHON_INSTALL_DIR")
    if not build or not site:
        pytest.skip("SYNCSEG_BUILD_DIR / SYNCSEG_PYTHON_INSTALL_DIR not given (run from ctest)")
    env = dict(os.environ, DESTDIR=str(tmp_path))
    subprocess.run(["cmake", "--install", build], check=True, capture_output=True, env=env)
    installed = str(tmp_path) + site
    assert os.path.exists(os.path.join(installed, "syncseg", "py.typed"))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = installed
    done = subprocess.run([sys.executable, "-c", "import syncseg; print(syncseg.__file__); "
                           "print(syncseg.closed_forms(0.5, 0.5).gamma_min)"],
                          capture_output=True, text=True, env=env, check=True)
    where, gamma_min = done.stdout.split()
    assert where.startswith(installed)
    assert float(gamma_min) > 0
