extends: [_helix.yaml, ../robustness/_plant_hydro0.5.yaml]
description: The reference plant with added mass and damping scaled by 0.5, on the helix.
