"""The `python` fusion plugin, through the CLI (an embedded interpreter) and the package."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

import gridfuse

HERE = pathlib.Path(__file__).resolve().parent
CYCLES = 25


def fusion(function, **params):
    return {"name": "Py", "plugin": "python",
            "params": {"module": "rules", "function": function, **params}}


OR = {"name": "OR", "plugin": "vote", "params": {"min_votes": "1"}}


def cli_run(cli, lab, out, fusions, check=True):
    env = dict(os.environ, PYTHONPATH=str(HERE))
    yaml = "[" + ", ".join(_flow(f) for f in fusions) + "]"
    p = subprocess.run([cli, "run", str(lab), "--out", str(out), "--json",
                        "--set", f"session.end.cycles={CYCLES}", "--set", f"fusion={yaml}"],
                       capture_output=True, text=True, env=env)
    if check and p.returncode != 0:
        raise AssertionError(p.stderr)
    return p


def _flow(value):
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_flow(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list):
        return "[" + ", ".join(_flow(v) for v in value) + "]"
    return f'"{value}"' if isinstance(value, str) else str(value)


@pytest.fixture(scope="module")
def lab(root):
    return root / "configs" / "thesis_lab.yaml"


def test_a_python_or_equals_vote_or_in_the_cli(cli, lab, tmp_path):
    cli_run(cli, lab, tmp_path, [OR, fusion("or_rule")])
    assert (tmp_path / "global" / "Py.csv").read_bytes() == \
        (tmp_path / "global" / "OR.csv").read_bytes()
    ours = (tmp_path / "measures" / "Py.csv").read_text().splitlines()
    theirs = (tmp_path / "measures" / "OR.csv").read_text().splitlines()
    assert len(ours) == len(theirs) > CYCLES
    assert [r.split(",")[:8] for r in ours] == [r.split(",")[:8] for r in theirs]  # Type I, II


def test_a_python_or_equals_vote_or_in_a_python_session(lab):
    s = gridfuse.Session(lab, overrides={"session.end.cycles": CYCLES,
                                         "fusion": [OR, fusion("or_rule")]}).run()
    assert np.array_equal(s.global_map("Py"), s.global_map("OR"))
    assert (s.global_map("OR") > 0).sum() > 100


def test_the_rule_sees_sensors_rates_args_and_its_state(lab):
    import rules
    s = gridfuse.Session(lab, overrides={
        "session.end.cycles": 3, "fusion": [fusion("counting", args={"k": 2, "name": "x"})]}).run()
    rows = s.measures("Py")
    assert [r["weight"] for r in rows[:len(s.sensors)]] == [float(i) for i in range(len(s.sensors))]
    seen = rules.LAST_STATE
    assert seen["cycles"] == [0, 1, 2]
    assert seen["args"] == {"k": 2, "name": "x"}
    assert seen["sensors"] == s.sensors
    rates = seen["rates"]  # of cycle 2: against the rule's fused grid of cycle 1
    assert len(rates) == len(s.sensors) and set(rates[0]) == {"TT", "FF", "TF", "FT", "UM"}
    assert seen["first_rates"] == [None] * len(s.sensors)
    assert seen["shape"] == s.local_geometry["shape"] and seen["dtype"] == "int32"
    assert seen["writeable"] is False


def session_file(lab, folder, fusion_yaml):
    """The thesis lab session in `folder` (worlds found by absolute path) with these fusion lines."""
    text = lab.read_text().replace("worlds/", f"{lab.parent}/worlds/")
    lines = text.splitlines()
    start = lines.index("fusion:")
    end = next(i for i, l in enumerate(lines) if i > start and l and not l.startswith(" "))
    path = folder / "session.yaml"
    path.write_text("\n".join(lines[:start] + ["fusion:", *fusion_yaml] + lines[end:]) + "\n")
    return path, start + 2  # the session file and the line of the first fusion entry


@pytest.mark.parametrize("params, message", [
    ("{module: no_such_rules}", "params.module: no Python module 'no_such_rules'"),
    ("{module: rules, function: nope}", "params.function: module 'rules'"),
    ("{module: rules, function: not_callable}", "'rules.not_callable' is not callable"),
])
def test_a_missing_rule_is_a_located_configuration_error(cli, lab, tmp_path, params, message):
    (tmp_path / "rules.py").write_text((HERE / "rules.py").read_text())  # beside the session
    path, line = session_file(lab, tmp_path, [f"  - {{name: Py, plugin: python, params: {params}}}"])
    p = subprocess.run([cli, "run", str(path), "--out", str(tmp_path / "out")],
                       capture_output=True, text=True, env={**os.environ, "PYTHONPATH": ""})
    assert p.returncode == 2, p.stderr
    assert f"{path}:{line}:" in p.stderr and message in p.stderr, p.stderr
    assert "fusion[0].params." in p.stderr
    assert not (tmp_path / "out").exists()


def test_a_rule_beside_its_session_file_is_found(cli, lab, tmp_path):
    (tmp_path / "rules.py").write_text((HERE / "rules.py").read_text())
    path, _ = session_file(lab, tmp_path, [
        "  - {name: OR, plugin: vote, params: {min_votes: '1'}}",
        "  - {name: Py, plugin: python, params: {module: rules, function: or_rule}}"])
    subprocess.run([cli, "run", str(path), "--out", str(tmp_path / "out"), "--set",
                    "session.end.cycles=5"], check=True, capture_output=True,
                   env={**os.environ, "PYTHONPATH": ""})
    assert (tmp_path / "out/global/Py.csv").read_bytes() == (tmp_path / "out/global/OR.csv").read_bytes()


@pytest.mark.parametrize("function, message", [
    ("wrong_shape", "returned a grid of shape (3, 4); the local grid is (28, 48)"),
    ("wrong_dtype", "returned a grid of dtype float64"),
    ("raises", "ValueError: rule failed at cycle 0"),
])
def test_a_failing_rule_stops_the_run_with_its_reason(cli, lab, tmp_path, function, message):
    p = cli_run(cli, lab, tmp_path / "out", [fusion(function)], check=False)
    assert p.returncode == 4, p.stderr
    assert message in p.stderr and "instance 'Py' (plugin 'python')" in p.stderr
    if function == "raises":  # the Python traceback, down to the line that raised
        assert "Traceback (most recent call last)" in p.stderr and "in helper" in p.stderr
    assert not (tmp_path / "out").exists()


def test_a_failing_rule_raises_in_python(lab):
    s = gridfuse.Session(lab, overrides={"session.end.cycles": 2, "fusion": [fusion("raises")]})
    with pytest.raises(gridfuse.PluginError, match="rule failed at cycle 0"):
        s.step()
