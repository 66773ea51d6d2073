extends: _helix.yaml
description: The helix from the paper's initial error, (0.6, 0.5, 0.4) m and (10, 15, 20) deg off the reference's start.
components:
  plant:
    parameters:
      eta0: [10.6, 0.5, 0.4, 0.17453292519943295, 0.2617993877991494, 1.9198621771937625]
