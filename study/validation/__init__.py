"""Validation harness: is a third party's controller FMU fit to run on the vehicle?

    python orchestrate.py validate CONTROLLER.fmu [--map MAP.yaml] [--suite SUITE.yaml]
           [--sample-period S] [--out DIR] [--jobs N]

  ports    the standard controller ports, the map file, the static checks
  suite    the suite file: cases (scenarios) and their acceptance criteria
  sandbox  each case in its own process, with a timeout and a memory limit
  reports  report.md, report.html, report.json, junit.xml
  harness  the whole: checks, cases, verdict, exit code (0 pass, 1 fail, 2 bad input)
"""
