"""Helpers of the test_core_*.py suites: where the CLI and the sources are, and running it.

The ctest entry (python/CMakeLists.txt) sets GYRONOISE_EXECUTABLE and GYRONOISE_SOURCE_DIR;
run by hand (PYTHONPATH=build/release/python /usr/bin/python3 -m pytest python/tests) they
are found from the package's place in the build tree.
"""
from __future__ import annotations

import json
import os
import pathlib
import subprocess

import pytest

import gyronoise

SOURCE_DIR = pathlib.Path(os.environ.get("GYRONOISE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
_BUILD_DIR = pathlib.Path(gyronoise.__file__).resolve().parents[2]
EXECUTABLE = pathlib.Path(os.environ.get("GYRONOISE_EXECUTABLE", _BUILD_DIR / "cli" / "gyronoise"))
SCENARIOS = SOURCE_DIR / "scenarios"
REFERENCE = SOURCE_DIR / "tests" / "data" / "reference"


def cli(*args: str | os.PathLike[str], cwd: os.PathLike[str] | None = None) -> str:
    """Runs the gyronoise CLI; returns its standard output (skips when it is not built)."""
    if not EXECUTABLE.exists():
        pytest.skip(f"the gyronoise CLI is not built ({EXECUTABLE})")
    done = subprocess.run([str(EXECUTABLE), *map(str, args)], capture_output=True, text=True, cwd=cwd)
    assert done.returncode == 0, done.stderr
    return done.stdout


def cli_json(*args: str | os.PathLike[str]) -> dict:
    return json.loads(cli(*args))
