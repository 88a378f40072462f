# Shared by the tests of the `syncseg` Python module (tools/python/). ctest runs them with
# PYTHONPATH at the build tree's package and SYNCSEG_CLI at the `syncseg` program; without
# the module built, every test is skipped.
import os
import subprocess
import sys

import pytest

syncseg = pytest.importorskip("syncseg", reason="the syncseg Python module is not built (tools/python/)")


@pytest.fixture(scope="session")
def cli():
    """Runs `syncseg` with the given arguments; returns the CompletedProcess (text)."""
    program = os.environ.get("SYNCSEG_CLI")
    if not program or not os.path.exists(program):
        pytest.skip("SYNCSEG_CLI does not name the syncseg program")

    def run(*args, check=True):
        done = subprocess.run([program, *map(str, args)], capture_output=True, text=True)
        if check and done.returncode != 0:
            raise AssertionError(f"syncseg {' '.join(map(str, args))} exited {done.returncode}: {done.stderr}")
        return done

    return run


def read_csv(path):
    """The rows of a CSV written by the CLI (tools/io/csv.hpp: '# key = value' lines, then a header row)."""
    with open(path) as f:
        lines = [line.rstrip("\n") for line in f if not line.startswith("#")]
    header = lines[0].split(",")
    return [dict(zip(header, line.split(","))) for line in lines[1:] if line]


def python_with_module():
    """The interpreter and environment the module was built for (for subprocesses)."""
    return sys.executable, dict(os.environ)
