# Baseline controller: PD, M_bar = diag of M_RB, no estimate of the dynamics.
labels: {controller: PD}
for_jacobi: [algorithm=jacobi]  # no delayed pairing to adjust, unlike the TDC of the paper base
components:
  controller:
    fmu: ../../build/fmus/PDController.fmu
    parameters:
      Kp: [2.25, 2.25, 2.25, 2.25, 2.25, 2.25]
      Kd: [3.0, 3.0, 3.0, 3.0, 3.0, 3.0]
