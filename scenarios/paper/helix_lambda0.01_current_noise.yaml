# Paper Fig. 13: lambda = 0.01 s with sensor noise and ocean current disturbance.
extends: _base.yaml
description: >-
  Paper Fig. 13: TDC at lambda = 0.01 s on the helix; ocean current (0.7071, 0.7071, 0) m/s in NED, the vehicle starting at rest; the paper's text is cut after '0.7071, 0.', read here as 1 m/s at 45 deg in the horizontal plane (fits 'x, y and psi are predominant'), plus Table 1's zero-mean Gaussian sensor noise (seed 1). Stand-in vehicle: the
  prolate spheroid of docs/plant.md (the paper's vehicle is not tabulated in its text).
labels:
  figures: [13]
  title: "lambda = 0.01 s with sensor noise and ocean current disturbance"
step: 0.01
components:
  plant:
    parameters:
      current: [0.7071, 0.7071, 0.0]
  sensors:
    parameters:   # Table 1
      sigma_eta: [1.0e-3, 1.0e-3, 1.0e-3, 1.7e-3, 1.7e-3, 1.7e-3]
      sigma_eta_dot: [1.0e-2, 1.0e-2, 1.0e-2, 1.0e-2, 1.0e-2, 1.0e-2]
      sigma_eta_ddot: [5.0e-2, 5.0e-2, 5.0e-2, 5.0e-2, 5.0e-2, 5.0e-2]
