"""How an FMU runs here (orchestration/fmi/binaries.py), decided before any run: from its
own binary, compiled from its sources as the FMI standard asks of an importer, or refused
in one line. Checked against FMUs of our own: the native FMUs with their binaries removed
(FMI 2.0 <SourceFiles>, FMI 3.0 buildDescription.xml) against the same FMUs as shipped,
bit for bit; tests/fmus/Scale3/, whose sources compile only with the build description's
definitions, include folder and second source set; the standard's own header for the
function prefix; and the cases that must be refused."""
import ctypes
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description

from fmus.native import build as native
from orchestration import api
from orchestration.fmi import binaries

ROOT = Path(__file__).resolve().parent.parent
HELIX = ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml"


@pytest.fixture(autouse=True)
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("TDC_COSIM_CACHE", str(tmp_path / "cache"))
    return tmp_path / "cache"


def without(fmu, out, prefix):
    """A copy of ``fmu`` without its members under ``prefix`` (binaries/, sources/)."""
    out = Path(out)
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(out, "w") as dst:
        for info in src.infolist():
            if not info.filename.startswith(prefix):
                dst.writestr(info, src.read(info))
    return out


def how(path):
    return binaries.how_it_runs(path, read_model_description(str(path)))


@pytest.mark.parametrize("fmi", [2, 3])
def test_the_native_tdc_compiled_from_its_sources_runs_the_paper_loop_bit_for_bit(fmi, fmus, tmp_path):
    native.build(["TDCController", "UnderwaterVehicle", "HelixTrajectory", "NavigationSensors"])
    shipped = native.fmu_path("TDCController", fmi=fmi)
    source = without(shipped, tmp_path / "TDCController.fmu", "binaries/")
    assert how(source).way == "sources" and how(shipped).way == "binary"
    swap = {str(fmus[n].resolve()): str(native.fmu_path(n, fmi=fmi)) for n in
            ("UnderwaterVehicle", "HelixTrajectory", "NavigationSensors", "TDCController")}
    runs = {}
    for label, controller in (("binary", shipped), ("sources", source)):
        swap[str(fmus["TDCController"].resolve())] = str(controller)
        r = api.simulate(HELIX, set=["stop_time=2"], swap=swap)
        assert r.error is None
        runs[label] = r
    assert runs["sources"].structure.components["controller"].runnable != source  # the compiled copy ran
    assert runs["binary"].results.dtype == runs["sources"].results.dtype
    assert np.array_equal(runs["binary"].results.view(np.float64), runs["sources"].results.view(np.float64))


def test_a_source_fmu_is_compiled_with_its_definitions_include_folders_and_every_source_set(c_fmu_builder, tmp_path):
    fmu = c_fmu_builder.source_fmu("Scale3", tmp_path)
    assert how(fmu).line == f"{fmu}: no binaries; compiled here from its sources for x86_64-linux"
    scenario = {"name": "scale", "step": 0.1, "stop_time": 0.3,
                "components": {"s": {"fmu": str(fmu), "parameters": {"u": 2.0}}},
                "record": ["s.y"]}
    r = api.simulate(scenario)
    assert r.error is None
    # GAIN 2.5 (a definition), 0.5 (offset.c: the second set, its own definition, strdup), SCALE_BIAS 0.25 (include/)
    assert list(r.results["s.y"]) == [2.5 * 2.0 + 0.5 + 0.25] * 4


def test_a_compiled_fmu_is_cached_by_its_content(c_fmu_builder, tmp_path, monkeypatch, cache):
    fmu = c_fmu_builder.source_fmu("Scale3", tmp_path)
    md = read_model_description(str(fmu))
    first = binaries.runnable(fmu, md)
    assert first.is_relative_to(cache) and (first.parent / "compile.log").is_file()
    with zipfile.ZipFile(first) as z:  # the original's members and the binary
        assert "binaries/x86_64-linux/Scale3.so" in z.namelist() and "sources/Scale3.c" in z.namelist()
    with monkeypatch.context() as m:
        m.setattr(binaries, "_compile", lambda *a: pytest.fail("compiled again"))
        assert binaries.runnable(fmu, md) == first
    (tmp_path / "other").mkdir()
    changed = c_fmu_builder.source_fmu("Scale3", tmp_path / "other")
    with zipfile.ZipFile(changed, "a") as z:  # other bytes: another copy
        z.writestr("documentation/index.html", "another archive")
    assert binaries.runnable(changed, read_model_description(str(changed))) != first


def test_fmi3_sources_that_define_a_function_prefix_export_the_actual_names(tmp_path):
    """fmi3Functions.h (the standard's, supplied by the importer): with FMI3_FUNCTION_PREFIX
    the functions are named <prefix>fmi3...; a shared library must use the actual names,
    which FMI3_OVERRIDE_FUNCTION_PREFIX gives."""
    sources = tmp_path / "sources"
    sources.mkdir()
    (sources / "p.c").write_text('#define FMI3_FUNCTION_PREFIX Model_\n#include "fmi3Functions.h"\n'
                                 'const char *fmi3GetVersion(void) { return "3.0"; }\n')
    md = type("MD", (), {"fmiVersion": "3.0"})()
    library = tmp_path / "p.so"
    build = binaries.Build((binaries.SourceSet(("p.c",), "C99"),))
    binaries._compile(tmp_path / "p.fmu", md, build, "gcc", sources, library, tmp_path / "log")
    lib = ctypes.CDLL(str(library))
    assert hasattr(lib, "fmi3GetVersion") and not hasattr(lib, "Model_fmi3GetVersion")


def _refusal(tmp_path, fmu):
    """orchestrate.py on a one-component scenario of ``fmu``: (exit code, stderr)."""
    scenario = tmp_path / "s.yaml"
    scenario.write_text(f"name: s\nstep: 0.1\nstop_time: 0.2\ncomponents:\n  c: {{fmu: {fmu}}}\n")
    r = subprocess.run([sys.executable, str(ROOT / "orchestrate.py"), str(scenario), "--quiet", "--out",
                        str(tmp_path / "out")], capture_output=True, text=True, env={**os.environ})
    return r.returncode, r.stderr.strip()


def test_a_source_fmu_that_does_not_compile_is_one_line_with_the_first_error_and_the_log(c_fmu_builder, tmp_path):
    fmu = c_fmu_builder.source_fmu("Scale3", tmp_path, drop=("include/scale.h",))
    with zipfile.ZipFile(fmu, "a") as z:
        z.writestr("sources/include/scale.h", "#define SCALE_OFFSET 0.5\nchar *scale_label(void)  /* ; lost */\n")
    code, err = _refusal(tmp_path, fmu)
    assert code == 2 and len(err.splitlines()) == 1, err
    assert "compiling its sources failed: " in err and "error" in err and "Traceback" not in err
    log = Path(err.rsplit("(the whole log: ", 1)[1].rstrip(")"))
    assert "$ " in log.read_text() and "scale.h" in log.read_text()


@pytest.mark.parametrize("xml, expected", [
    ('<SourceFileSet compilerOptions="-fplugin=/tmp/evil.so"><SourceFile name="Scale3.c"/></SourceFileSet>',
     "compilerOptions '-fplugin=/tmp/evil.so' is not one this importer passes on"),
    ('<SourceFileSet compilerOptions="-Wl,-rpath,/x"><SourceFile name="Scale3.c"/></SourceFileSet>',
     "compilerOptions '-Wl,-rpath,/x' is not one"),
    ('<SourceFileSet><SourceFile name="../../etc/x.c"/></SourceFileSet>',
     "names the source file '../../etc/x.c': expected a path inside sources/"),
    ('<SourceFileSet><SourceFile name="/etc/x.c"/></SourceFileSet>', "expected a path inside sources/"),
    ('<SourceFileSet><SourceFile name="Scale3.c"/><IncludeDirectory name="../.."/></SourceFileSet>',
     "names the include directory '../..'"),
    ('<SourceFileSet><SourceFile name="missing.c"/></SourceFileSet>',
     "lists sources/missing.c, which the FMU does not have"),
    ('<SourceFileSet language="Fortran"><SourceFile name="Scale3.c"/></SourceFileSet>',
     "its sources are in Fortran"),
])
def test_a_build_description_that_reaches_outside_or_asks_too_much_is_refused(c_fmu_builder, tmp_path, xml, expected):
    fmu = c_fmu_builder.source_fmu("Scale3", tmp_path, drop=("buildDescription.xml",))
    with zipfile.ZipFile(fmu, "a") as z:
        z.writestr("sources/buildDescription.xml", f'<fmiBuildDescription fmiVersion="3.0"><BuildConfiguration '
                                                   f'modelIdentifier="Scale3">{xml}</BuildConfiguration>'
                                                   f'</fmiBuildDescription>')
    code, err = _refusal(tmp_path, fmu)
    assert code == 2 and len(err.splitlines()) == 1 and expected in err, err


def test_without_a_compiler_a_source_fmu_is_refused_saying_so(c_fmu_builder, tmp_path, monkeypatch):
    fmu = c_fmu_builder.source_fmu("Scale3", tmp_path)
    monkeypatch.setenv("CC", "no-such-compiler")
    h = how(fmu)
    assert h.way == "none" and h.line == (f"{fmu}: no binaries and sources, but no C compiler here (gcc, or $CC): "
                                          f"install gcc to compile it")


def _fmi1(tmp_path, kind, binary="binaries/win64/Old.dll"):
    """An FMI 1.0 FMU's model description (the standard's 1.0 layout), with ``binary``."""
    element = '<Implementation><CoSimulation_StandAlone><Capabilities/></CoSimulation_StandAlone></Implementation>' \
        if kind == "cs" else ""
    xml = (f'<?xml version="1.0"?><fmiModelDescription fmiVersion="1.0" modelName="Old" modelIdentifier="Old" '
           f'guid="{{old}}" numberOfContinuousStates="0" numberOfEventIndicators="0"><ModelVariables>'
           f'<ScalarVariable name="y" valueReference="0" causality="output"><Real/></ScalarVariable>'
           f'</ModelVariables>{element}</fmiModelDescription>')
    fmu = tmp_path / f"Old_{kind}.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.writestr("modelDescription.xml", xml)
        z.writestr(binary, b"not loaded")
    return fmu


@pytest.mark.parametrize("kind", ["cs", "me"])
@pytest.mark.parametrize("binary", ["binaries/win64/Old.dll", "sources/Old.c"])
def test_an_fmi1_fmu_without_a_linux64_binary_is_refused_in_one_line(tmp_path, kind, binary):
    """FMI 1.0 runs from its binary (tests/test_fmi1.py); one that has only a Windows binary or
    sources (FMI 1.0 lists none in its model description) is refused before any run."""
    code, err = _refusal(tmp_path, _fmi1(tmp_path, kind, binary))
    assert code == 2 and len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert "FMI 1.0 with" in err and "runs here from a linux64 binary only" in err, err
