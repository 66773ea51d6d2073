# Where the TDC loop stops being stable: a grid of the sample period lambda against the
# bandwidth of the desired error dynamics, e'' + Kd e' + Kp e = 0 with Kp = wn^2 and
# Kd = 2 wn (critically damped; the paper's Kp = 2.25, Kd = 3 is wn = 1.5 rad/s).
# The paper discusses lambda from 0.01 to 0.1 s.
#   python orchestrate.py campaign scenarios/campaigns/sample_period_vs_gain.yaml --out docs/campaign-results/sample_period_vs_gain --overwrite
description: >-
  TDC on the paper's helix (32 s, nominal plant, no current or noise) for lambda from
  0.005 to 0.2 s against the natural frequency wn of the error dynamics from 0.5 to
  24 rad/s (Kp = wn^2, Kd = 2 wn on every axis).
base: ../paper/helix_lambda0.01.yaml
grid:
  step: [0.005, 0.01, 0.02, 0.05, 0.1, 0.2]          # lambda, s
  omega_n: [0.5, 1.0, 1.5, 3.0, 6.0, 12.0, 24.0]     # rad/s
derive:
  controller.Kp: omega_n**2 * [1, 1, 1, 1, 1, 1]
  controller.Kd: 2 * omega_n * [1, 1, 1, 1, 1, 1]
pass:                     # stable and tracking: within 10 cm and 0.1 rad throughout
  position_error_max_m: 0.1
  attitude_error_max_rad: 0.1
timeout: 600
