# Fixtures of the Python module's tests: the command line beside the module (ctest sets
# PM_CLI_PATH and PM_SOURCE_DIR; run by hand they default to the source tree's build/).
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("PM_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
CLI = pathlib.Path(os.environ.get("PM_CLI_PATH", SOURCE_DIR / "build" / "photonmap"))


@pytest.fixture
def source_dir():
    return SOURCE_DIR


def run_cli(*args, cwd=None):
    """`photonmap ARGS`: (exit code, stderr)."""
    r = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True, cwd=cwd,
                       timeout=300)
    return r.returncode, r.stderr


@pytest.fixture
def cli():
    return run_cli
