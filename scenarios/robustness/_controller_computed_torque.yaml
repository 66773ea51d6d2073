# Baseline controller: computed torque, the nominal model: the reference vehicle's parameters (its defaults), no current.
labels: {controller: computed torque}
for_jacobi: [algorithm=jacobi]  # no delayed pairing to adjust, unlike the TDC of the paper base
components:
  controller:
    fmu: ../../build/fmus/ComputedTorqueController.fmu
    parameters:
      Kp: [2.25, 2.25, 2.25, 2.25, 2.25, 2.25]
      Kd: [3.0, 3.0, 3.0, 3.0, 3.0, 3.0]
