"""Shared fixtures of the Python module's tests: the repository and the m3po CLI.

ctest sets PYTHONPATH to build/python and M3PO_BINARY to the CLI it built
(tests/python/CMakeLists.txt); run by hand, the defaults are the repository's build/.
"""

import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def repo():
    return REPO


@pytest.fixture(scope="session")
def cli():
    """run(*args) -> the JSON object `m3po args... --json` prints."""
    binary = os.environ.get("M3PO_BINARY", str(REPO / "build" / "bin" / "m3po"))

    def run(*args):
        done = subprocess.run([binary, *map(str, args), "--json"], capture_output=True, text=True, check=False)
        assert done.returncode == 0, f"m3po {' '.join(map(str, args))}: {done.stderr}"
        return json.loads(done.stdout)

    return run
