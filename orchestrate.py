#!/usr/bin/env python3
"""Run a co-simulation scenario: python orchestrate.py scenario.yaml (see --help)."""
import signal
import sys
from pathlib import Path

# SIGTERM outside a run's steps (which end cleanly on it, orchestration/run.py) unwinds as an
# exit: a run folder being written is left as it was, not half-renamed
signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(128 + signum))

sys.path.insert(0, str(Path(__file__).resolve().parent))

try:
    from orchestration.fmi import exit_process  # noqa: E402
    from study.cli import main  # noqa: E402
except KeyboardInterrupt:  # Ctrl-C while Python loads: nothing started, nothing to say
    print("interrupted", file=sys.stderr)
    sys.exit(130)

if __name__ == "__main__":
    exit_process(main())
