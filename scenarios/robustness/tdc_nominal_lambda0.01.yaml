# Robustness: time-delay control on the nominal plant, lambda = 0.01 s.
extends: [../paper/_base.yaml, _controller_tdc.yaml, _plant_nominal.yaml, _lambda0.01.yaml]
description: Robustness of the claim that only M_RB is needed; time-delay control on the nominal plant, lambda = 0.01 s, the helix of the paper, stand-in vehicle of docs/plant.md.
