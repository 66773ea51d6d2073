# Robustness: time-delay control on the nominal plant in the (0.7071, 0.7071, 0) m/s current, lambda = 0.01 s.
extends: [../paper/_base.yaml, _controller_tdc.yaml, _plant_current.yaml, _lambda0.01.yaml]
description: Robustness of the claim that only M_RB is needed; time-delay control on the nominal plant in the (0.7071, 0.7071, 0) m/s current, lambda = 0.01 s, the helix of the paper, stand-in vehicle of docs/plant.md.
