# Paper Figs. 9-10: lambda = 0.1 s with ocean current disturbance.
extends: _base.yaml
description: >-
  Paper Figs. 9-10: TDC at lambda = 0.1 s on the helix; ocean current (0.7071, 0.7071, 0) m/s in NED, the vehicle starting at rest; the paper's text is cut after '0.7071, 0.', read here as 1 m/s at 45 deg in the horizontal plane (fits 'x, y and psi are predominant'). Stand-in vehicle: the
  prolate spheroid of docs/plant.md (the paper's vehicle is not tabulated in its text).
labels:
  figures: [9, 10]
  title: "lambda = 0.1 s with ocean current disturbance"
step: 0.1
components:
  plant:
    parameters:
      current: [0.7071, 0.7071, 0.0]   # NED, m/s; the vehicle starts at rest
