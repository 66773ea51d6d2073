extends: _helix.yaml
description: The helix with Table 1's zero-mean Gaussian sensor noise (seed 1).
components:
  sensors:
    parameters:
      sigma_eta: [1.0e-3, 1.0e-3, 1.0e-3, 1.7e-3, 1.7e-3, 1.7e-3]
      sigma_eta_dot: [1.0e-2, 1.0e-2, 1.0e-2, 1.0e-2, 1.0e-2, 1.0e-2]
      sigma_eta_ddot: [5.0e-2, 5.0e-2, 5.0e-2, 5.0e-2, 5.0e-2, 5.0e-2]
