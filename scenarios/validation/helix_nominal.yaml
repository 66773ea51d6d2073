extends: _helix.yaml
description: The reference plant with nominal hydrodynamics on the helix.
