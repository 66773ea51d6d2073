"""Campaigns: many runs in local processes, or on a Dask cluster that the test starts on
the loopback address; the results do not depend on where a run ran."""
import csv
import json
from pathlib import Path

import pytest

from study import cli

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "scenarios" / "paper"
SHORT = ["--set", "stop_time=2.0"]
CASES = [PAPER / "helix_lambda0.01.yaml", PAPER / "helix_lambda0.1.yaml", PAPER / "helix_lambda0.1_current_noise.yaml"]


@pytest.fixture(scope="module")
def local(fmus, tmp_path_factory):
    out = tmp_path_factory.mktemp("local")
    assert cli.main(["campaign", *map(str, CASES), "--out", str(out), "--jobs", "2", "--quiet"] + SHORT) == 0
    return out


def test_campaign_writes_every_run_and_a_summary(local):
    """Each row's metrics are its run's: the two runs without noise equal the independent
    loop of tests/reference_loop.py over the same 2 s within 0.1 %; the noisy one differs."""
    from fmpy import read_model_description
    from reference_loop import reference_metrics
    from test_reference_loop import vehicle_parameters
    rows = list(csv.DictReader(open(local / "campaign.csv")))
    assert [r["name"] for r in rows] == [c.stem for c in CASES]
    assert not any(r["error"] for r in rows)
    params = vehicle_parameters(read_model_description(str(ROOT / "build" / "fmus" / "UnderwaterVehicle.fmu")))
    for row, lam in zip(rows[:2], (0.01, 0.1)):
        ref = reference_metrics(params, lam, stop=2.0)
        for key in ("position_error_max_m", "position_error_rms_m", "attitude_error_max_rad", "attitude_error_rms_rad"):
            assert float(row[key]) == pytest.approx(ref[key], rel=1e-3), (row["name"], key)
    assert float(rows[2]["position_error_rms_m"]) != pytest.approx(float(rows[1]["position_error_rms_m"]), rel=1e-3)
    assert all((local / c.stem / "results.csv").exists() for c in CASES)
    assert len(json.loads((local / "campaign.json").read_text())) == 3


@pytest.fixture(scope="module")
def dask_scheduler(tmp_path_factory):
    """A real Dask scheduler and two worker processes on 127.0.0.1, stopped afterwards."""
    from dask_cluster import LocalCluster
    with LocalCluster(tmp_path_factory.mktemp("dask"), cwd=ROOT) as cluster:
        yield cluster.address


def test_the_same_campaign_on_a_dask_cluster_gives_the_same_results(local, dask_scheduler, tmp_path):
    assert cli.main(["campaign", *map(str, CASES), "--out", str(tmp_path), "--scheduler", dask_scheduler,
                     "--quiet"] + SHORT) == 0
    for c in CASES:
        assert (tmp_path / c.stem / "results.csv").read_bytes() == (local / c.stem / "results.csv").read_bytes()


def test_a_bad_scenario_in_a_campaign_is_reported_and_the_others_run(fmus, tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"extends: {PAPER / '_base.yaml'}\nstep: -1\n")
    assert cli.main(["campaign", str(bad), str(CASES[0]), "--out", str(tmp_path / "out"), "--jobs", "1",
                     "--quiet"] + SHORT) == 1
    assert "bad: bad input" in capsys.readouterr().out
    assert (tmp_path / "out" / CASES[0].stem / "results.csv").exists()


def test_an_unreachable_scheduler_is_one_clear_line(fmus, tmp_path, capsys):
    import socket
    with socket.socket() as s:  # a loopback port nothing listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    assert cli.main(["campaign", str(CASES[0]), "--out", str(tmp_path), "--scheduler", f"tcp://127.0.0.1:{port}",
                     "--quiet"]) == 1  # the environment failed, not the files: exit 1 (issue 27)
    assert f"cannot reach the Dask scheduler at tcp://127.0.0.1:{port}" in capsys.readouterr().err
