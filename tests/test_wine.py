"""Windows-only FMUs on Linux (orchestration/remote/wine.py): the FMU's win64 DLL in the
C server fmi2server.c, under wine, as a remote slave. Checked against the in-process run
of the same C compiled for linux64: the test FMUs of tests/fmus/ (every FMI 2.0 type,
strings along connections, feedthrough, a stop request, a failure in initialization with
its log), the native TDC in the paper loop and in a validation; the same server compiled
for linux64 gives the in-process run bit for bit, also under ASan and UBSan; and what
cannot run says so in one line before any run."""
import io
import json
import os
import resource
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description
from test_binaries import without
from test_remote import SCENARIOS

from fmus.native import build as native
from orchestration.fmi import binaries
from orchestration.remote import Host, wine
from orchestration.resolve import resolve
from orchestration.run import simulate
from orchestration.sandbox import Limits
from orchestration.scenario import load
from study import cli

ROOT = Path(__file__).resolve().parent.parent
HELIX = ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml"
FMI2_SCENARIOS = ["every FMI 2.0 type", "integers, strings and feedthrough along connections", "a stop request",
                  "a failure in initialization"]
MODELS = ["Counter", "Feedthrough", "FailInit", "Dahlquist", "Feedthrough3"]


@pytest.fixture(scope="module")
def builds(c_fmu_builder, tmp_path_factory):
    """The same C test FMUs twice, under the same file names: linux64 only, and win64 only."""
    out = {}
    for platform in ("linux64", "win64"):
        folder = tmp_path_factory.mktemp(platform)
        out[platform] = {m: c_fmu_builder.build(m, folder, platform=platform) for m in MODELS}
    return out


@pytest.fixture(scope="module")
def tdc_win64(tmp_path_factory):
    """Our native TDC as Simulink Coder on Windows would hand it over: binaries/win64 only."""
    native.build(["TDCController"])
    return without(native.fmu_path("TDCController"), tmp_path_factory.mktemp("win") / "TDCController.fmu",
                   ("binaries/linux64/", "sources/"))


def _recorded(scenario_text, tmp_path, loader=None):
    s = tmp_path / "s.yaml"
    s.write_text(scenario_text)
    series, error = simulate(resolve(load(s)), loader=loader)
    return series.recorded(), error


@pytest.mark.parametrize("name", FMI2_SCENARIOS)
def test_the_c_server_gives_the_in_process_run_bit_for_bit(builds, tmp_path, name):
    """The protocol alone, without wine: the server compiled with gcc serving linux64 FMUs."""
    text = SCENARIOS[name](builds["linux64"])
    (t1, v1), e1 = _recorded(text, tmp_path)
    (t2, v2), e2 = _recorded(text, tmp_path, wine.loader(Host(namespaces="none"), "linux64"))
    assert np.array_equal(t1, t2) and np.array_equal(v1, v2, equal_nan=True)
    assert e1 == e2


def test_the_c_server_is_clean_under_address_and_undefined_behaviour_sanitizers(builds, tmp_path, monkeypatch):
    exe = tmp_path / "fmi2server-asan"
    subprocess.run(["gcc", *wine.CFLAGS, "-O1", "-g", "-fsanitize=address,undefined", "-fno-sanitize-recover=all",
                    "-I", str(binaries.HEADERS), str(wine.SOURCE), "-o", str(exe), "-ldl"], check=True)
    monkeypatch.setattr(wine, "server", lambda platform="win64": exe)
    host = Host(namespaces="none", env={"ASAN_OPTIONS": "detect_leaks=1:exitcode=99"},
                limits=Limits(memory_bytes=resource.RLIM_INFINITY))  # ASan's shadow memory: terabytes reserved
    for name in ("integers, strings and feedthrough along connections", "a stop request",
                 "a failure in initialization"):
        text = SCENARIOS[name](builds["linux64"])
        (t1, v1), e1 = _recorded(text, tmp_path)
        (t2, v2), e2 = _recorded(text, tmp_path, wine.loader(host, "linux64"))
        assert np.array_equal(v1, v2, equal_nan=True) and e1 == e2, name
        for used in host.stats.values():
            assert "Sanitizer" not in used["stderr"] and "runtime error" not in used["stderr"], used["stderr"]


def _cli(scenario_text, tmp_path, tag):
    s = tmp_path / f"{tag}.yaml"
    s.write_text(scenario_text)
    out = tmp_path / f"out_{tag}"
    code = cli.main([str(s), "--out", str(out), "--quiet", "--plots", "none"])
    results = (out / "results.csv").read_bytes() if (out / "results.csv").exists() else None
    metrics = json.loads((out / "metrics.json").read_text()) if (out / "metrics.json").exists() else {}
    return code, results, {k: v for k, v in metrics.items() if k not in ("wall_time_s", "real_time_factor", "core")}


@pytest.mark.parametrize("name", FMI2_SCENARIOS)
def test_windows_only_fmus_under_wine_give_the_linux_run_bit_for_bit(builds, tmp_path, capsys, name):
    """The same C as win64 DLLs under wine (a process of their own each) and as linux64
    libraries in the master: the same exit code, results.csv bytes, metrics and error line."""
    got = {}
    for platform in ("linux64", "win64"):
        code, results, metrics = _cli(SCENARIOS[name](builds[platform]), tmp_path, platform)
        err = capsys.readouterr().err.replace(str(builds[platform]["Counter"].parent), "FOLDER")
        got[platform] = (code, results, metrics, err)
    assert got["win64"] == got["linux64"]
    if name == "a failure in initialization":
        assert got["win64"][0] != 0 and "fmi2ExitInitializationMode" in got["win64"][3] and "logged" in got["win64"][3]


def test_the_paper_loop_with_the_win64_tdc_under_wine_equals_the_linux64_one(fmus, tdc_win64):
    """Wine's C runtime (mingw-w64's libm) may round the last bit of sin and cos otherwise
    than glibc's: seen, 263 of 230,472 values of the 32 s run differ, by at most 4.3e-19,
    all near zero (roll, sway). The bound is the issue's 1e-12; the times are the same."""
    lin = resolve(load(HELIX, ["stop_time=4", f"components.controller.fmu={native.fmu_path('TDCController')}"]))
    win = resolve(load(HELIX, ["stop_time=4", f"components.controller.fmu={tdc_win64}"]))
    assert win.components["controller"].way == "wine" and lin.components["controller"].way == "binary"
    a, ea = simulate(lin)
    b, eb = simulate(win)
    (ta, va), (tb, vb) = a.recorded(), b.recorded()
    assert ea is None and eb is None and np.array_equal(ta, tb)
    assert np.abs(va - vb).max() <= 1e-12


def _run(args, env=None):
    r = subprocess.run([sys.executable, str(ROOT / "orchestrate.py"), *map(str, args)], capture_output=True,
                       text=True, env={**os.environ, **(env or {})})
    return r.returncode, r.stderr.strip()


def test_how_a_windows_only_fmu_runs_is_said_once_before_any_run(builds, tdc_win64, tmp_path):
    def how(path, interface="co-simulation"):
        return binaries.how_it_runs(path, read_model_description(str(path)), interface)
    h = how(tdc_win64)
    assert h.way == "wine" and h.platforms == ("win64",) and "runs under wine" in h.line
    for path, interface, what in ((builds["win64"]["Feedthrough3"], "co-simulation", "FMI 3.0 co-simulation"),
                                  (builds["win64"]["Dahlquist"], "model-exchange", "FMI 2.0 model-exchange")):
        h = how(path, interface)
        assert h.way == "none" and f"under wine for FMI 2.0 co-simulation only, not {what}" in h.line, h.line
    # a machine without wine: one line naming the Debian packages, exit 2, nothing run
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    for prog in ("gcc", "x86_64-w64-mingw32-gcc"):
        (bin_dir / prog).symlink_to(shutil.which(prog))
    s = tmp_path / "s.yaml"
    s.write_text(f"step: 0.1\nstop_time: 0.2\ncomponents:\n  c: {{fmu: {tdc_win64}}}\n")
    code, err = _run([s, "--quiet", "--out", tmp_path / "out"], {"PATH": f"{Path(sys.executable).parent}:{bin_dir}"})
    assert code == 2 and len(err.splitlines()) == 1, err
    assert "its win64 binary under wine, install the Debian packages wine64 wine" in err
    assert not (tmp_path / "out").exists()


def test_validate_runs_a_windows_only_controller_under_wine_in_its_sandbox(tdc_win64, tmp_path):
    code, err = _run(["validate", tdc_win64, "--vehicle", "spheroid", "--out", tmp_path / "v", "--quiet"])
    report = (tmp_path / "v" / "report.md").read_text()
    assert code == 0, err + report
    assert "PASS: 12 of 12 cases passed" in err or "12 of 12" in report
    assert "its win64 binary runs under wine" in report


def test_a_campaign_runs_a_windows_only_controller_locally_and_on_dask(fmus, tdc_win64, tmp_path):
    """Each run's worker process routes the win64 controller through wine as a plain run does:
    two local workers, and a Dask cluster's two (started here on 127.0.0.1), give the same
    bytes; both are the linux64 TDC's campaign within 1e-12."""
    from dask_cluster import LocalCluster
    cases = [str(HELIX), str(HELIX.with_name("helix_lambda0.1.yaml"))]
    common = ["--set", "stop_time=2.0", "--quiet"]

    def campaign(out, fmu, *where):
        code = cli.main(["campaign", *cases, "--out", str(out), "--set", f"components.controller.fmu={fmu}",
                         *common, *where])
        assert code == 0
        return {Path(c).stem: (out / Path(c).stem / "results.csv").read_bytes() for c in cases}
    native.build(["TDCController"])
    linux = campaign(tmp_path / "linux", native.fmu_path("TDCController"), "--jobs", "2")
    local = campaign(tmp_path / "local", tdc_win64, "--jobs", "2")
    (tmp_path / "dask").mkdir()
    with LocalCluster(tmp_path / "dask", cwd=ROOT) as cluster:
        on_dask = campaign(tmp_path / "dask_out", tdc_win64, "--scheduler", cluster.address)
    assert on_dask == local
    for name in linux:
        a, b = (np.loadtxt(io.BytesIO(x[name]), delimiter=",", skiprows=1) for x in (linux, local))
        assert a.shape == b.shape and np.abs(a - b).max() <= 1e-12, name
