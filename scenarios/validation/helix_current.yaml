extends: [_helix.yaml, ../robustness/_plant_current.yaml]
description: The reference plant in the paper's current, (0.7071, 0.7071, 0) m/s in NED, starting at rest.
