"""Shared set-up of the Python module's tests (ctest runs them with PYTHONPATH on the build
tree's package and the programs' paths in UCHOSMA_TUNE / UCHOSMA_VERIFY)."""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("UCHOSMA_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))

# Keys whose values are wall-clock times: everything else must be equal between the program and
# the module for the same problem, options and seed.
TIMING_KEYS = {"elapsed_seconds", "timing"}


def without_timing(value):
    """A JSON value with every timing key removed, at any depth."""
    if isinstance(value, dict):
        return {k: without_timing(v) for k, v in value.items() if k not in TIMING_KEYS}
    if isinstance(value, list):
        return [without_timing(v) for v in value]
    return value


def program(name):
    """The path of a program of the build tree (the test fails, not skips, when it is missing:
    a comparison with the program must never silently compare nothing)."""
    path = os.environ.get(name)
    assert path, name + " is not set (ctest sets it)"
    assert os.access(path, os.X_OK), path + " is not an executable"
    return path


def run_program(args, expect=None):
    done = subprocess.run(args, capture_output=True, text=True, check=False)
    if expect is not None:
        assert done.returncode in expect, (done.returncode, done.stderr)
    return done


def read_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


@pytest.fixture
def tiny():
    return SOURCE / "tests" / "tuner" / "tiny.toml"
