# What `python orchestrate.py report scenarios/robustness/ --out docs/robustness-results/`
# makes of this folder's runs (study/report.py): the runs are found by their labels
# (controller, plant; lambda is each run's step).
kind: robustness
controllers: [TDC, computed torque, PD]     # rows in this order
plants:                                     # labels.plant of the _plant_*.yaml partials
  - {label: nominal, short: nominal, added_mass_scale: 1.0}
  - {label: added mass and damping x0.5, short: x0.5, added_mass_scale: 0.5}
  - {label: added mass and damping x1.5, short: x1.5, added_mass_scale: 1.5}
  - {label: "current (0.7071, 0.7071, 0) m/s", short: current}
claims:
  spread:           # the TDC's largest errors across the hydrodynamic plants: within a factor
    controller: TDC
    plants: [nominal, x0.5, x1.5]
    within: 3
  baseline_ratio:   # computed torque / TDC on every mismatched plant: at least
    controller: TDC
    baseline: computed torque
    plants: [x0.5, x1.5, current]
    at_least: 10
detail_plant: x1.5                          # the error-against-time figure
