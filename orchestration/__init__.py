"""The generic co-simulation master: it runs any FMI co-simulation FMUs as a scenario
describes, and knows nothing of vehicles, the TDC or the paper (those are in ``study``).

Map of the package (after libcosim's headers):
  errors        BadInput (exit 2) and RunFailure (exit 1): what every module raises
  fmi/          thin slave wrappers per FMI version (fmi2, fmi3) over fmpy
  execution     slaves + connections + integer clock, the algorithm bound once, observers told
  algorithm     how an execution is stepped (gauss-seidel, jacobi)
  observer      what records it (time series; CSV and MAT writers)
  scenario      the YAML scenario format: load, extends, --set, checks; resolve (pure)
  run           one scenario: execution built, stepped, results written
  runfolder     a run's folder: written atomically, read back by reports, harness, campaigns
  metrics       tracking errors from recorded pose signals; plots: one function per figure
  campaign      many runs: local processes or a Dask cluster
  ssp           SSP 1.0 export and import; libcosim: the same runs in libcosim
  describe      port tables of FMUs
  cli           the command line, which a project extends (study/cli.py)
"""
