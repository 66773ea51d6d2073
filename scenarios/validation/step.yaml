# A step of the reference from rest at the origin, at t = 1 s; the suite gives the axis
# and size with --set reference.amplitude[i]=...
extends: ../paper/_base.yaml
description: A step of the reference in one axis from rest at the origin, at t = 1 s; 15 s.
stop_time: 15.0
components:
  reference:
    fmu: ../../build/fmus/StepTrajectory.fmu
    parameters: {t_step: 1.0}
  plant:
    parameters:
      eta0: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
