"""FMI call sequences against each of our FMUs (issue 12): tests/fmi_fuzz.py, each FMU in
its own process, fixed seeds. Every call returns a status; no process crashes or hangs.
TDC_FUZZ=long runs 20 times as many sequences."""
import os
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
SEQUENCES = 30 * (20 if os.environ.get("TDC_FUZZ") == "long" else 1)
CALLS = 40


@pytest.mark.parametrize("name", ["UnderwaterVehicle", "TDCController", "ComputedTorqueController", "PDController",
                                  "HelixTrajectory", "StepTrajectory", "NavigationSensors"])
def test_random_call_sequences_always_get_a_status(fmus, name):
    done = subprocess.run([sys.executable, str(HERE / "fmi_fuzz.py"), str(fmus[name]), "12", str(SEQUENCES), str(CALLS)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, f"exit {done.returncode}: {done.stderr[-2000:]}"
    lines = done.stdout.splitlines()
    assert len(lines) == SEQUENCES
    statuses = Counter(s for line in lines for s in line.split()[1:])
    assert set(statuses) <= {"0", "1", "2", "3", "4"}
    assert statuses["0"] and (statuses["2"] or statuses["3"] or statuses["4"])  # both paths were taken
