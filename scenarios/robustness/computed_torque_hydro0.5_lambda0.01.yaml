# Robustness: the computed-torque baseline (nominal model) on the plant with added mass and damping x0.5, lambda = 0.01 s.
extends: [../paper/_base.yaml, _controller_computed_torque.yaml, _plant_hydro0.5.yaml, _lambda0.01.yaml]
description: Robustness of the claim that only M_RB is needed; the computed-torque baseline (nominal model) on the plant with added mass and damping x0.5, lambda = 0.01 s, the helix of the paper, stand-in vehicle of docs/plant.md.
