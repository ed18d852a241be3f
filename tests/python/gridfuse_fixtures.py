"""Fixtures and helpers shared by the Python tests (run by CTest: `ctest -R python`)."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def cli():
    """The gridfuse command of the build under test."""
    path = os.environ.get("GRIDFUSE_CLI")
    if not path:
        pytest.fail("GRIDFUSE_CLI is not set (run the tests through ctest)")
    return path


@pytest.fixture(scope="session")
def run_cli(cli):
    def run(*args, check=True):
        p = subprocess.run([cli, *map(str, args)], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"gridfuse {' '.join(map(str, args))} exited {p.returncode}:\n"
                                 f"{p.stderr}")
        return p
    return run


def without_timings(manifest_path):
    """A manifest without what differs between two runs of the same session: times and memory."""
    m = json.loads(pathlib.Path(manifest_path).read_text())
    for key in ("wall_time_s", "peak_rss_mb", "timing_s"):
        m.pop(key, None)
    return m


def folder_files(folder):
    folder = pathlib.Path(folder)
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())
