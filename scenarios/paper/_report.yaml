# What `python orchestrate.py report scenarios/paper/ --out docs/paper-results/` makes of
# this folder's runs (study/report.py, study/claims.py): the paper's figures, and each
# claim of its text with the runs that test it and the thresholds of its verdict.
kind: paper
figures:            # the paper's figure numbers and captions; each run's labels.figures picks its own
  3: Position error for lambda = 0.01 s
  4: Attitude error for lambda = 0.01 s
  5: Position error for lambda = 0.1 s
  6: Attitude error for lambda = 0.1 s
  7: Position error for lambda = 0.1 s with non-zero initial error
  8: Attitude error for lambda = 0.1 s with non-zero initial error
  9: Position error for lambda = 0.1 s with ocean current disturbance
  10: Attitude error for lambda = 0.1 s with ocean current disturbance
  11: Position error for lambda = 0.01 s with ocean current disturbance
  12: Attitude error for lambda = 0.01 s with ocean current disturbance
  13: Tracking errors for lambda = 0.01 s with sensor noise and ocean current disturbance
  14: Tracking errors for lambda = 0.1 s with sensor noise and ocean current disturbance
trajectory: helix_lambda0.01        # Fig. 2 is drawn from this run's reference
phases:                             # s: the speed profile of the helix (section 4)
  accelerating: [0.0, 5.0]
  cruising: [5.0, 27.0]
  decelerating: [27.0, 32.0]
claims:
  lambda_ratio:     # 1. "nearly five times": agrees when both ratios of the maxima fall in the band
    small: helix_lambda0.01
    large: helix_lambda0.1
    band: [3.5, 6.5]
  phases:           # 2. larger errors while accelerating and decelerating
    runs: [helix_lambda0.01, helix_lambda0.1]
    late_cruise: [10.0, 25.0]
  initial_error:    # 3. converge to a small set: after `after`, within `factor` of the nominal run
    run: helix_lambda0.1_initial_error
    nominal: helix_lambda0.1
    after: 10.0
    factor: 1.5
  current:          # 4. oscillations at lambda = 0.1 s with the current, not at 0.01 s
    large: helix_lambda0.1_current
    small: helix_lambda0.01_current
    window: [0.0, 5.0]
    swing: 0.1      # a swing: a local extremum above this fraction of the window's largest error
  noise:            # 5. satisfactory under noise, better at the lower delay
    small: helix_lambda0.01_current_noise
    large: helix_lambda0.1_current_noise
