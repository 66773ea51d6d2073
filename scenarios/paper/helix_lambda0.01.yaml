# Paper Figs. 3-4: position and attitude errors for lambda = 0.01 s.
extends: base.yaml
description: >-
  Paper Figs. 3-4: TDC at lambda = 0.01 s on the helix, nominal plant (stand-in
  prolate-spheroid vehicle), no current, no noise, vehicle starting on the reference.
step: 0.01
components:
  controller:
    parameters: {sample_period: 0.01}
