"""The Python API (docs/api.md): the doc's first example runs as written, and its numbers
are those of the same runs through orchestrate.py; a campaign and a validation through the
API give what their commands give."""
import csv
import json
import re
from pathlib import Path

import numpy as np
import pytest

from study import api, cli

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "scenarios" / "paper"


def _blocks():
    return re.findall(r"```python\n(.*?)```", (ROOT / "docs" / "api.md").read_text(), re.S)


def test_the_docs_first_example_runs_and_gives_the_commands_numbers(fmus, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(ROOT)
    names = {}
    exec(_blocks()[0], names)
    r, c = names["r"], names["c"]
    assert cli.main([str(PAPER / "helix_lambda0.01.yaml"), "--set", "stop_time=5", "--out", str(tmp_path / "a"),
                     "--quiet", "--plots", "none"]) == 0
    m = json.loads((tmp_path / "a" / "metrics.json").read_text())
    assert r.metrics["tracking"] == m["tracking"]
    with open(tmp_path / "a" / "results.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0][1:] == list(r.results.dtype.names[1:])
    assert np.array_equal(np.array(rows[1:], float), np.column_stack([r.results[n] for n in r.results.dtype.names]))
    (tmp_path / "current.yaml").write_text(f"extends: {PAPER / '_base.yaml'}\nname: in_a_current\nstop_time: 5.0\n"
                                           "components:\n  plant:\n    parameters: {current: [0.5, 0.0, 0.0]}\n")
    assert cli.main([str(tmp_path / "current.yaml"), "--out", str(tmp_path / "b"), "--quiet", "--plots", "none"]) == 0
    assert json.loads((tmp_path / "b" / "metrics.json").read_text())["tracking"] == c.metrics["tracking"]
    printed = capsys.readouterr().out.split()
    assert float(printed[0]) == r.metrics["tracking"]["position_error_max_m"]


def test_a_scenario_as_data_or_with_a_bad_key_is_what_a_file_would_give(fmus, tmp_path):
    from orchestration.errors import BadInput
    loop = {"extends": str(PAPER / "_base.yaml"), "stop_time": 1.0}
    r = api.simulate(loop, out=tmp_path / "out")
    assert r.folder == tmp_path / "out" and (tmp_path / "out" / "results.csv").exists()
    assert r.results.shape == (101,) and r.structure.name == "scenario"
    with pytest.raises(BadInput, match="unknown key 'stop_tim'"):
        api.simulate({**loop, "stop_tim": 2.0})
    assert not list(tmp_path.glob("*.yaml"))  # nothing written to pass the data


def test_a_campaign_and_a_validation_through_the_api(fmus, tmp_path):
    from test_campaign_files import rows_of, write_twenty
    from test_validation import MISBEHAVING_SUITE, VALIDATION
    res = api.campaign(write_twenty(tmp_path), tmp_path / "c", workers=2)
    assert res.recorded == res.total == 20 and len(res.runs) == 20
    by_run = {r["run"]: r for r in rows_of(tmp_path / "c")}
    for row in res.runs:
        assert repr(float(row["position_error_max_m"])) == by_run[row["run"]]["position_error_max_m"]
    (tmp_path / "suite.yaml").write_text(MISBEHAVING_SUITE.replace("VALIDATION", str(VALIDATION)))
    v = api.validate(fmus["TDCController"], suite=tmp_path / "suite.yaml", out=tmp_path / "v")
    assert (v.verdict, v.exit_code) == ("pass", 0) and v.report == json.loads((tmp_path / "v" / "report.json").read_text())
