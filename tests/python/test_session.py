"""The gridfuse package against the CLI: same outputs, documented arrays, located errors."""

import sys
import threading

import numpy as np
import pytest

import gridfuse
from gridfuse_fixtures import folder_files, without_timings

CYCLES = 12


@pytest.fixture(scope="module")
def lab(root):
    return root / "configs" / "thesis_lab.yaml"


def test_plugins_lists_every_kind_with_parameters():
    found = {(p["name"], p["kind"]): p for p in gridfuse.plugins()}
    assert ("vote", "fusion") in found and ("sim_lab", "driver") in found
    assert ("laser_endpoints", "logical-sensor") in found and ("python", "fusion") in found
    vote = found[("vote", "fusion")]
    assert [q["name"] for q in vote["params"]] == ["min_votes"]
    assert vote["params"][0]["default"] == "majority"


def test_stepped_session_writes_what_the_cli_writes(lab, run_cli, tmp_path):
    # One thread against three: the same bytes either way.
    run_cli("run", lab, "--out", tmp_path / "cli", "--seed", 7, "--set", f"session.end.cycles={CYCLES}",
            "--threads", 1)
    s = gridfuse.Session(lab, seed=7, overrides={"session.end.cycles": CYCLES}, threads=3)
    cycles = 0
    while s.step():
        cycles += 1
        assert s.cycle == cycles
    assert cycles == CYCLES and s.finished and not s.step()
    assert s.result["end_reason"] == "cycles"
    s.write(tmp_path / "py")
    files = folder_files(tmp_path / "cli")
    assert files == folder_files(tmp_path / "py") and "global/OR.csv" in files
    for f in files:
        if f != "manifest.json":
            assert (tmp_path / "cli" / f).read_bytes() == (tmp_path / "py" / f).read_bytes(), f
    assert without_timings(tmp_path / "cli" / "manifest.json") == \
        without_timings(tmp_path / "py" / "manifest.json")


def test_arrays_have_the_documented_shape_and_meaning(lab, tmp_path):
    s = gridfuse.Session(lab, overrides={"session.end.cycles": 5})
    s.step()
    before = s.global_map("OR")
    assert before.flags.writeable and before.flags.owndata  # a copy while the session runs
    s.run()
    g = s.geometry("OR")
    m = s.global_map("OR")
    assert m.dtype == np.int32 and m.shape == g["shape"] and m.ndim == 2
    assert not m.flags.writeable and m.base is not None  # a view once finished
    with pytest.raises(ValueError):
        m[0, 0] = 1
    assert set(np.unique(m)) <= {-1, 0, 1}  # OR: occupied, free, unknown
    assert (m == 1).sum() > 0 and (m == -1).sum() > 0
    # the CSV the CLI writes is the same grid, row i = X index i
    s.write(tmp_path / "out")
    csv = np.loadtxt(tmp_path / "out" / "global" / "OR.csv", delimiter=",", dtype=np.int32)
    assert np.array_equal(csv, m)
    # a whole map as the value replaces it, as --set does
    short = gridfuse.Session(lab, overrides={"session.end": {"cycles": 2}}).run()
    assert short.cycle == 2 and short.result["end_reason"] == "cycles"
    local = s.local_map("US1")
    assert local.shape == s.local_geometry["shape"]
    assert s.local_heading == "robot"
    turned = gridfuse.Session(lab, overrides={"local_grid.heading": "map"})
    assert turned.local_heading == "map"
    p = s.probability("LogOdds")
    assert p.dtype == np.float32 and p.shape == s.global_map("LogOdds").shape
    assert 0.0 <= p.min() and p.max() <= 1.0 and p.max() > 0.5 > p.min()
    assert "conflict" in s.layers("Evidential")
    with pytest.raises(gridfuse.Error, match="keeps no probability layer"):
        s.probability("OR")
    rows = s.measures("AdpWA1")
    assert len(rows) == 5 * len(s.sensors)
    assert {"cycle", "sensor", "TT", "FF", "TF", "FT", "UM", "type2", "weight"} <= set(rows[0])
    assert len(s.path()) == 5
    assert s.manifest["cycles"] == 5 and s.manifest["seed"] == s.seed


def test_errors_are_located_like_the_cli(lab, run_cli):
    with pytest.raises(gridfuse.ConfigError) as e:
        gridfuse.Session(lab, overrides={"session.end.cycles": "many"})
    cli = run_cli("validate", lab, "--set", "session.end.cycles=many", check=False)
    message = str(e.value)
    assert "session.end.cycles" in message and message.splitlines()[0] in cli.stderr
    with pytest.raises(gridfuse.PluginLoadError, match="vote"):
        gridfuse.Session(lab, overrides={"fusion[OR].plugin": "voet"})
    with pytest.raises(gridfuse.Error, match="no fusion instance 'nope'"):
        gridfuse.Session(lab, overrides={"session.end.cycles": 1}).global_map("nope")
    assert issubclass(gridfuse.ConfigError, gridfuse.Error)
    assert issubclass(gridfuse.Error, RuntimeError)


def test_the_gil_is_released_while_cycles_run(lab):
    # A worker thread runs the whole session. If the binding held the GIL through the C++ run,
    # this thread could not run any Python until the session had finished, and would only ever
    # see its last cycle; with the GIL released it watches the cycles go by.
    s = gridfuse.Session(lab)
    total = gridfuse.Session(lab).run().cycle
    t = threading.Thread(target=s.run)
    old = sys.getswitchinterval()
    sys.setswitchinterval(0.05)
    try:
        seen = set()
        t.start()
        while t.is_alive():
            seen.add(s.cycle)
        t.join()
    finally:
        sys.setswitchinterval(old)
    assert s.cycle == total > 20
    assert len({c for c in seen if 0 < c < total}) >= 2, sorted(seen)


def test_evaluate_returns_what_the_cli_writes(root, run_cli, tmp_path):
    design = root / "configs" / "experiments" / "adpwa.yaml"
    r = gridfuse.evaluate(design, out=tmp_path / "py", repetitions=2, jobs=2)
    run_cli("evaluate", design, "--out", tmp_path / "cli", "--repetitions", 2, "--jobs", 1)
    for f in ("measures.csv", "stats.json"):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    assert (tmp_path / "py" / "report.html").is_file()
    assert r["stats"]["repetitions"] == 2
    assert set(r["stats"]["algorithms"]) == {row["algorithm"] for row in r["measures"]}
    lines = (tmp_path / "cli" / "measures.csv").read_text().splitlines()
    assert len(r["measures"]) == len(lines) - 1
    first = r["measures"][0]
    assert isinstance(first["experiment"], str) and isinstance(first["repetition"], int)
    assert isinstance(first["OO"], float) and 0.0 <= first["OO"] <= 1.0
