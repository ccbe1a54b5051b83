"""Shared fixtures of the Python module's tests.

CTest runs them with PYTHONPATH at the build's module directory and sets COOP_EXECUTABLE (the
`coop` command, for comparisons with its output) and COOP_FIXTURES (the repository's fixtures/
folder). Run by hand:

    PYTHONPATH=build/python COOP_EXECUTABLE=build/coop /usr/bin/python3 -m pytest python/tests
"""
import json
import os
import pathlib
import subprocess

import pytest

import coop

HERE = pathlib.Path(__file__).resolve().parent


@pytest.fixture(scope="session")
def fixtures():
    return pathlib.Path(os.environ.get("COOP_FIXTURES", HERE.parent.parent / "fixtures"))


@pytest.fixture(scope="session")
def scenario_path(fixtures):
    return str(fixtures / "paper_peeling.yaml")


@pytest.fixture(scope="session")
def state_path(fixtures):
    return str(fixtures / "states" / "paper_moving.yaml")


@pytest.fixture(scope="session")
def scenario(scenario_path):
    return coop.load_scenario(scenario_path)


@pytest.fixture(scope="session")
def model(scenario):
    return scenario.model


@pytest.fixture(scope="session")
def moving(state_path, model):
    """(ObjectState, CooperativeInput) of fixtures/states/paper_moving.yaml."""
    return coop.load_state(state_path, model)


@pytest.fixture(scope="session")
def coop_executable():
    path = os.environ.get("COOP_EXECUTABLE")
    if not path:
        pytest.skip("COOP_EXECUTABLE is not set (the coop command to compare with)")
    return path


def run_coop(executable, *args):
    """Runs the coop command (no shell) and returns the CompletedProcess."""
    return subprocess.run([executable, *args], capture_output=True, text=True, check=False)


@pytest.fixture(scope="session")
def eval_json(coop_executable, scenario_path, state_path):
    """`coop eval` of the paper's scenario at the moving state, parsed."""
    done = run_coop(coop_executable, "eval", scenario_path, "--state", state_path)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)
