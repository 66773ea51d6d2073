# Paper Figs. 7-8: lambda = 0.1 s with non-zero initial error.
extends: _base.yaml
description: >-
  Paper Figs. 7-8: TDC at lambda = 0.1 s on the helix; the vehicle starts 0.6, 0.5, 0.4 m and 10, 15, 20 deg off the reference's start, at rest. Stand-in vehicle: the
  prolate spheroid of docs/plant.md (the paper's vehicle is not tabulated in its text).
labels:
  figures: [7, 8]
  title: "lambda = 0.1 s with non-zero initial error"
step: 0.1
components:
  plant:
    parameters:
      # the reference's start plus (0.6, 0.5, 0.4) m and (10, 15, 20) deg in roll, pitch, yaw
      eta0: [10.6, 0.5, 0.4, 0.17453292519943295, 0.2617993877991494, 1.9198621771937625]
