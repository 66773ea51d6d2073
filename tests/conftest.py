import shutil
import tempfile
from pathlib import Path

import pytest

from fmus import build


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
