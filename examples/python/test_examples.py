"""The Python examples run as documented and write what they say."""

import pathlib
import runpy
import sys

import pytest

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]


def run_example(name, *args):
    old = sys.argv
    sys.argv = [name, *map(str, args)]
    try:
        with pytest.raises(SystemExit) as done:
            runpy.run_path(str(HERE / name), run_name="__main__")
    finally:
        sys.argv = old
    assert done.value.code == 0


def test_run_session_plots_the_maps(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    run_example("run_session.py", ROOT / "configs" / "thesis_lab.yaml", "--out", tmp_path,
                "--cycles", 20)
    out = capsys.readouterr().out
    assert "thesis-lab: 20 cycles, ended by cycles" in out and "cycle 10: occupied cells" in out
    png = (tmp_path / "maps.png").read_bytes()
    assert png.startswith(b"\x89PNG") and len(png) > 10000
    assert (tmp_path / "global" / "OR.csv").is_file() and (tmp_path / "manifest.json").is_file()


def test_rank_rule_ranks_the_python_rule_beside_the_builtins(tmp_path, capsys):
    run_example("rank_rule.py", "--out", tmp_path, "--repetitions", 2)
    out = capsys.readouterr().out
    for name in ("TrustMedian", "AdpWA1", "LogOdds", "fault-free", "dark"):
        assert name in out
    assert "Sign test TrustMedian vs AdpWA1" in out
    measures = (tmp_path / "measures.csv").read_text().splitlines()
    assert len(measures) == 1 + 3 * 2 * 3  # experiments x repetitions x algorithms
    assert any(line.split(",")[2] == "TrustMedian" for line in measures[1:])
    assert (tmp_path / "report.html").is_file()
