"""This project's study of time-delay control, on top of the generic master
(``orchestration``) and the FMUs (``fmus``):

  cli          orchestrate.py: the master's commands plus build, report, validate;
               our FMUs built before a scenario that names them is resolved
  report       reports over a folder of scenarios, chosen by its _report.yaml
  claims       the paper's claims, measured (runs and thresholds from _report.yaml)
  condition26  the paper's stability condition (26) on the reference vehicle
  validation/  the harness for a third party's controller FMU
  inprocess    the paper loop without FMI: the yardstick of tests and benchmarks
  tracking     the tracking errors and the command, this study's analysis of every run
               (registered with the master's orchestration/analysis.py on import)
"""
from . import tracking  # noqa: E402,F401  (registers the tracking analysis with the master)
