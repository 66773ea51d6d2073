# Paper Figs. 3-4: lambda = 0.01 s.
extends: _base.yaml
description: >-
  Paper Figs. 3-4: TDC at lambda = 0.01 s on the helix; nominal plant, no current, no noise; the vehicle starts on the reference at rest. Stand-in vehicle: the
  prolate spheroid of docs/plant.md (the paper's vehicle is not tabulated in its text).
labels:
  figures: [3, 4]
  title: "lambda = 0.01 s"
step: 0.01
