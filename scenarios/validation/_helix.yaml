# The validation loop on the paper's helix: reference, sensors, the controller under test
# (the harness puts it in place of 'controller'), the reference plant.
extends: ../paper/_base.yaml
description: Validation case on the paper's helix (32 s), the reference plant of docs/plant.md.
