#!/usr/bin/env python3
"""Run a co-simulation scenario: python orchestrate.py scenario.yaml (see --help)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from orchestration.fmi import exit_process  # noqa: E402
from study.cli import main  # noqa: E402

if __name__ == "__main__":
    exit_process(main())
