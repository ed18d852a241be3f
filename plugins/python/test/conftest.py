"""The python plugin's tests share the Python package's fixtures (tests/python)."""

import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[3] / "tests" / "python"))

from gridfuse_fixtures import cli, root, run_cli  # noqa: E402,F401  (pytest fixtures)
