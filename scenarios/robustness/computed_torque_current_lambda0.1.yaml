# Robustness: the computed-torque baseline (nominal model) on the nominal plant in the (0.7071, 0.7071, 0) m/s current, lambda = 0.1 s.
extends: [../paper/_base.yaml, _controller_computed_torque.yaml, _plant_current.yaml, _lambda0.1.yaml]
description: Robustness of the claim that only M_RB is needed; the computed-torque baseline (nominal model) on the nominal plant in the (0.7071, 0.7071, 0) m/s current, lambda = 0.1 s, the helix of the paper, stand-in vehicle of docs/plant.md.
