extends: [_helix.yaml, ../robustness/_plant_hydro1.5.yaml]
description: The reference plant with added mass and damping scaled by 1.5, on the helix.
