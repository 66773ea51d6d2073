"""Co-simulation master and tooling for the TDC underwater-vehicle FMUs.

Map of the package (after libcosim's headers):
  fmi/          thin slave wrappers per FMI version (fmi2, fmi3) over fmpy
  execution     slaves + connections + integer clock; knows nothing of vehicles
  algorithm     how an execution is stepped (gauss-seidel, jacobi)
  observer      what records it (time series; CSV and MAT writers)
  scenario      the YAML scenario format: load, extends, --set, checks, resolution
  run           one scenario: execution built, stepped, results written
  metrics       tracking errors from recorded signals; plots: their figures
  campaign      many runs: local processes or a Dask cluster
  report        reports over a folder of scenarios (the paper's figures and claims)
  validation/   the harness for a third party's controller FMU
  ssp           SSP 1.0 export and import; libcosim: the same runs in libcosim
  build         FMU sources -> build/fmus/<ModelIdentifier>.fmu; describe: port tables
  inprocess     the paper loop without FMI (the yardstick for tests and benchmarks)
  cli           orchestrate.py
"""
