"""Shared fixtures: the CLI binary the Python results are compared with (POSICAST_CLI, set by ctest)."""
import json
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("POSICAST_CLI")
    if not path or not os.path.exists(path):
        pytest.fail("POSICAST_CLI must name the posicast binary (ctest sets it)")

    def run(*args):
        out = subprocess.run([path, *map(str, args), "--json"], check=True, capture_output=True, text=True)
        return json.loads(out.stdout)

    run.path = path
    return run
