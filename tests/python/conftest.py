"""Fixtures of the Python module's tests (run by ctest: PYTHONPATH is the
build tree's python/ folder, FAPBAYES_CLI the command line built with it)."""
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(__file__).resolve().parents[2]
SHARED = SOURCE.parent / "shared"


@pytest.fixture(scope="session")
def source():
    return SOURCE


@pytest.fixture(scope="session")
def manifest():
    return SOURCE / "data" / "synthetic-ckplus" / "synthetic-manifest.csv"


@pytest.fixture(scope="session")
def shared():
    if not SHARED.is_dir():
        pytest.skip(f"{SHARED} is absent: the tests of the reference material are skipped")
    return SHARED


@pytest.fixture(scope="session")
def cli():
    exe = os.environ.get("FAPBAYES_CLI")
    if not exe or not os.access(exe, os.X_OK):
        pytest.fail("FAPBAYES_CLI must name the fapbayes executable (ctest sets it)")

    def run(*args, check=True):
        r = subprocess.run([exe, *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"fapbayes {' '.join(map(str, args))} exited {r.returncode}: {r.stderr}")
        return r

    return run
