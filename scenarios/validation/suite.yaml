# The shipped validation suite: python orchestrate.py validate CONTROLLER.fmu (docs/validation.md).
#
# Every case is a scenario of this folder, run with the controller under test in place of
# the 'controller' component, at the sample period given to the harness (the plant's RK4
# step is the one its scenario sets); every case runs
# twice (the results must be the same bit for bit), in its own process.
#
# Thresholds are set from what this project's TDCController achieves at lambda = 0.01 s
# (measured with this suite on 2026-12-12; the values are in the comments), with a margin
# of about three, so that a controller as good as the paper's passes with room and one
# that does not cancel the vehicle's dynamics fails (the PD baseline's errors are metres).
# Criteria: docs/validation.md. Always checked as well: the run finishes, the recorded
# state, reference and command are finite, and the second run equals the first.
description: >-
  Reference plants (nominal, added mass and damping x0.5 and x1.5, current, sensor noise,
  initial error) on the paper's helix, and a step in each axis from rest.
defaults:
  reference_wall_time_s: 1.0   # what our TDC needs per case here (0.4-1.0 s): a case still running
                               # after 20 times that, and 60 s at least, is killed (it hangs)
  criteria:
    wall_time_max_s: 30        # TDC: 0.4-1.0 s per case here; 30 s leaves room for slow machines
    tau_force_max_N: 2000      # TDC needs at most 1020 N (y and z steps of 1 m); 2000 N: a thruster budget
    tau_moment_max_Nm: 1000    # TDC needs at most 450 N.m (the current case)

cases:
  helix_nominal:
    scenario: helix_nominal.yaml
    description: The reference plant, nominal hydrodynamics, on the helix.
    criteria:                  # TDC: 1.22e-3 m, 4.24e-4 m, 4.17e-3 rad, 1.51e-3 rad, 4.95e-4 m, 1.28e-3 rad
      position_error_max_m: 5.0e-3
      position_error_rms_m: 2.5e-3
      attitude_error_max_rad: 0.02
      attitude_error_rms_rad: 0.012
      final_position_error_m: 2.0e-3
      final_attitude_error_rad: 6.0e-3
  helix_hydro0.5:
    scenario: helix_hydro0.5.yaml
    description: Added mass and damping x0.5, the controller unchanged.
    criteria:                  # TDC: 8.18e-4 m, 3.02e-4 m, 1.85e-3 rad, 6.74e-4 rad, 5.05e-4 m, 5.76e-4 rad
      position_error_max_m: 5.0e-3
      position_error_rms_m: 2.5e-3
      attitude_error_max_rad: 0.02
      attitude_error_rms_rad: 0.012
      final_position_error_m: 2.0e-3
      final_attitude_error_rad: 6.0e-3
  helix_hydro1.5:
    scenario: helix_hydro1.5.yaml
    description: Added mass and damping x1.5, the controller unchanged.
    criteria:                  # TDC: 1.68e-3 m, 5.74e-4 m, 6.77e-3 rad, 2.44e-3 rad, 4.78e-4 m, 2.04e-3 rad
      position_error_max_m: 5.0e-3
      position_error_rms_m: 2.5e-3
      attitude_error_max_rad: 0.02
      attitude_error_rms_rad: 0.012
      final_position_error_m: 2.0e-3
      final_attitude_error_rad: 6.0e-3
  helix_current:
    scenario: helix_current.yaml
    description: The paper's current, (0.7071, 0.7071, 0) m/s in NED, unknown to the controller.
    criteria:                  # TDC: 1.25e-3 m, 7.92e-4 m, 7.04e-3 rad, 3.88e-3 rad, 4.58e-4 m, 1.68e-3 rad
      position_error_max_m: 5.0e-3
      position_error_rms_m: 2.5e-3
      attitude_error_max_rad: 0.02
      attitude_error_rms_rad: 0.012
      final_position_error_m: 2.0e-3
      final_attitude_error_rad: 6.0e-3
  helix_noise:
    scenario: helix_noise.yaml
    description: Table 1's sensor noise (position 1 mm, angles 1.7 mrad, rates 1e-2, accelerations 5e-2).
    criteria:                  # TDC: 4.93e-3 m, 2.42e-3 m, 6.62e-3 rad, 3.33e-3 rad, 2.83e-3 m, 2.68e-3 rad
      position_error_max_m: 0.015
      position_error_rms_m: 7.5e-3
      attitude_error_max_rad: 0.02
      attitude_error_rms_rad: 0.01
      final_position_error_m: 0.01
      final_attitude_error_rad: 0.01
  helix_initial_error:
    scenario: helix_initial_error.yaml
    description: Start (0.6, 0.5, 0.4) m and (10, 15, 20) deg off the reference.
    criteria:                  # TDC: 0.877 m and 0.470 rad (the initial error itself), 0.142 m, 0.0759 rad, 4.95e-4 m, 1.28e-3 rad
      position_error_max_m: 0.96      # 1.1 x the initial error: it must not grow
      position_error_rms_m: 0.3
      attitude_error_max_rad: 0.52    # 1.1 x the initial error
      attitude_error_rms_rad: 0.2
      final_position_error_m: 2.0e-3
      final_attitude_error_rad: 6.0e-3
  # Steps of 1 m and 0.2 / 0.2 / 0.5 rad at t = 1 s from rest. Kp = 2.25, Kd = 3 give a
  # critically damped pair at -1.5: 2 % settling in 5.83 / 1.5 = 3.89 s and no overshoot,
  # which the TDC meets (3.89 s, 0 in every axis).
  step_x: {scenario: step.yaml, set: ["reference.amplitude[1]=1.0"], description: "1 m step in x.",
           criteria: {settling_time_max_s: 5.0, overshoot_max: 0.05, final_position_error_m: 1.0e-3}}
  step_y: {scenario: step.yaml, set: ["reference.amplitude[2]=1.0"], description: "1 m step in y.",
           criteria: {settling_time_max_s: 5.0, overshoot_max: 0.05, final_position_error_m: 1.0e-3}}
  step_z: {scenario: step.yaml, set: ["reference.amplitude[3]=1.0"], description: "1 m step in z.",
           criteria: {settling_time_max_s: 5.0, overshoot_max: 0.05, final_position_error_m: 1.0e-3}}
  step_phi: {scenario: step.yaml, set: ["reference.amplitude[4]=0.2"], description: "0.2 rad step in roll.",
             criteria: {settling_time_max_s: 5.0, overshoot_max: 0.05, final_attitude_error_rad: 1.0e-3}}
  step_theta: {scenario: step.yaml, set: ["reference.amplitude[5]=0.2"], description: "0.2 rad step in pitch.",
               criteria: {settling_time_max_s: 5.0, overshoot_max: 0.05, final_attitude_error_rad: 1.0e-3}}
  step_psi: {scenario: step.yaml, set: ["reference.amplitude[6]=0.5"], description: "0.5 rad step in yaw.",
             criteria: {settling_time_max_s: 5.0, overshoot_max: 0.05, final_attitude_error_rad: 1.0e-3}}
