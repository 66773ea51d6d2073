import os
import shutil
import tempfile
from pathlib import Path

import pytest

import study  # noqa: F401  (the tracking analysis, registered as orchestrate.py registers it)
from fmus import build


def pytest_sessionstart(session):
    """No test runs where the sandbox's layers are missing: many tests measure them, and
    none may run hostile code with less (a sandbox refuses then, and those tests would fail
    one by one, late). TDC_TESTS_WITHOUT_SANDBOX=1 runs the suite anyway, for the tests
    that need no sandbox; the others fail with the sandbox's refusal."""
    from orchestration.sandbox import SandboxUnavailable, layer
    try:
        layer("bwrap"), layer("unshare")
    except SandboxUnavailable as e:
        if os.environ.get("TDC_TESTS_WITHOUT_SANDBOX") != "1":
            pytest.exit(f"{e}; scripts/setup.sh --dev installs it (or set TDC_TESTS_WITHOUT_SANDBOX=1 to run the "
                        f"tests that need no sandbox)", returncode=3)


@pytest.fixture(scope="session")
def fmus():
    """Every FMU, built (or found up to date) once per test session: name -> path."""
    return build.build()


@pytest.fixture
def unzipped(tmp_path_factory):
    """extract(fmu) -> folder, removed afterwards (fmpy's extract() leaves them)."""
    made = []

    def _extract(path):
        from fmpy import extract
        d = tempfile.mkdtemp(prefix="fmu_")
        made.append(d)
        return extract(str(path), unzipdir=d)

    yield _extract
    for d in made:
        shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="session")
def third_party(tmp_path_factory):
    """The FMUs of tests/third_party/, built with pythonfmu as their 'vendor' would."""
    import subprocess
    import sys
    out = tmp_path_factory.mktemp("third_party")
    built = {}
    for src in sorted((Path(__file__).parent / "third_party").glob("*.py")):
        tool = "pythonfmu3" if "pythonfmu3" in src.read_text() else "pythonfmu"  # FMI 3.0 or 2.0
        r = subprocess.run([sys.executable, "-m", tool, "build", "-f", str(src), "-d", str(out)],
                           capture_output=True, text=True, cwd=out)
        assert r.returncode == 0, r.stderr
        built[src.stem] = out / f"{src.stem}.fmu"
    return built


@pytest.fixture(scope="session")
def c_fmu_builder():
    """tests/fmus/build.py: builds the C test FMUs (build(name, folder, extra_flags), models())."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("c_fmu_build", Path(__file__).parent / "fmus" / "build.py")
    builder = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(builder)
    return builder


@pytest.fixture(scope="session")
def c_fmus(c_fmu_builder, tmp_path_factory):
    """The FMUs of tests/fmus/, written in C as another tool would export them, built with gcc."""
    return c_fmu_builder.build_all(tmp_path_factory.mktemp("c_fmus"))
