# Monte Carlo of the paper's TDC (eq. 33) on the helix: 100 vehicles, currents and noise
# draws, each at lambda = 0.01 s and 0.1 s (the same 100 draws at both: the difference
# between the two is the sample period's, not the draws'). The controller keeps the
# nominal M_bar of the base; only the plant changes.
#   python orchestrate.py campaign scenarios/campaigns/tdc_monte_carlo.yaml --out docs/campaign-results/tdc_monte_carlo --overwrite
description: >-
  TDC on the paper's helix (32 s) with the plant's added mass and its damping (linear and
  quadratic) each scaled by a factor uniform in [0.5, 1.5], an ocean current of speed
  uniform in [0, 1] m/s in a direction uniform over the horizontal plane, and Table 1's
  sensor noise with a fresh seed per run; 100 draws at lambda = 0.01 s and at 0.1 s.
base: ../paper/helix_lambda0.1_current_noise.yaml     # Table 1 noise; step and current set below
seed: 2026
grid:
  step: [0.01, 0.1]                                   # lambda, s
monte_carlo:
  samples: 100
  draws:
    added_mass_scale: {uniform: [0.5, 1.5]}
    damping_scale: {uniform: [0.5, 1.5]}
    current_speed: {uniform: [0.0, 1.0]}              # m/s
    current_direction: {uniform: [-pi, pi]}           # rad from north, in the horizontal plane
    seed: {integers: [1, 2147483647]}                 # the sensors' noise seed
derive:
  plant.added_mass: added_mass_scale * nominal('plant.added_mass')
  plant.D_lin: damping_scale * nominal('plant.D_lin')
  plant.D_quad: damping_scale * nominal('plant.D_quad')
  plant.current: [current_speed * cos(current_direction), current_speed * sin(current_direction), 0]
pass:                     # the paper's "good tracking": within 5 cm and 0.05 rad throughout
  position_error_max_m: 0.05
  attitude_error_max_rad: 0.05
timeout: 600
