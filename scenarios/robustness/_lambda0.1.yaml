# lambda = 0.1 s: macro step and controller sample period.
labels: {lambda: 0.1}
step: 0.1
components:
  controller:
    parameters: {sample_period: 0.1}
