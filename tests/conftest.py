import shutil
import tempfile
from pathlib import Path

import pytest

from orchestration import build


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
