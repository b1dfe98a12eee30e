"""Shared fixtures of the Python module's tests (run by ctest as test `python`).

ctest sets PYTHONPATH to the build's python folder, DEMCAL_BINARY to the command and
DEMCAL_SOURCE_DIR to the source tree; run by hand:
    PYTHONPATH=build/python DEMCAL_BINARY=build/apps/demcal python3 -m pytest tests/python
"""
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("DEMCAL_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


@pytest.fixture(scope="session")
def source():
    return SOURCE


@pytest.fixture
def demcal_command():
    binary = os.environ.get("DEMCAL_BINARY", str(SOURCE / "build" / "apps" / "demcal"))
    if not pathlib.Path(binary).exists():
        pytest.fail(f"the demcal command is not at {binary} (set DEMCAL_BINARY)")

    def run(*args, cwd=None, check=True):
        return subprocess.run([binary, *map(str, args)], cwd=cwd or SOURCE, check=check,
                              capture_output=True, text=True)
    return run


@pytest.fixture(scope="session")
def li2022_data():
    """../shared/data/li2022 beside the project (the paper's data, never copied into it)."""
    path = SOURCE.parent / "shared" / "data" / "li2022"
    if not (path / "snapshots").is_dir():
        pytest.fail(f"the paper's data is missing: {path} (../shared/data/li2022 beside the project; "
                    "CI always has it)")
    return path
