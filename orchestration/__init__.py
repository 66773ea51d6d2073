"""Co-simulation master and tooling for the TDC underwater-vehicle FMUs.

Map of the package (after libcosim's headers):
  build        FMU sources -> build/fmus/<ModelIdentifier>.fmu
  fmi/         thin slave wrappers per FMI version (fmi2, fmi3) over fmpy
  scenario     the YAML scenario format: load, extends, --set, checks
  execution    slaves + connections + integer clock; knows nothing of vehicles
  algorithm    how an execution is stepped (gauss-seidel, jacobi)
  observer     what records it (time series, CSV, MAT)
  metrics      tracking errors from recorded signals
  cli          `orchestrate.py`
"""
