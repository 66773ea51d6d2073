# lambda = 0.01 s: the base's macro step and sample period.
labels: {lambda: 0.01}
