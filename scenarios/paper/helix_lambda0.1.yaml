# Paper Figs. 5-6: lambda = 0.1 s.
extends: _base.yaml
description: >-
  Paper Figs. 5-6: TDC at lambda = 0.1 s on the helix; nominal plant, no current, no noise; the vehicle starts on the reference at rest. Stand-in vehicle: the
  prolate spheroid of docs/plant.md (the paper's vehicle is not tabulated in its text).
labels:
  figures: [5, 6]
  title: "lambda = 0.1 s"
step: 0.1
