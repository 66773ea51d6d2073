# Robustness: the PD baseline on the nominal plant, lambda = 0.01 s.
extends: [../paper/_base.yaml, _controller_pd.yaml, _plant_nominal.yaml, _lambda0.01.yaml]
description: Robustness of the claim that only M_RB is needed; the PD baseline on the nominal plant, lambda = 0.01 s, the helix of the paper, stand-in vehicle of docs/plant.md.
