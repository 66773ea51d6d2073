# The shipped validation suite: python orchestrate.py validate CONTROLLER.fmu (docs/validation.md).
#
# Every case is a scenario of this folder, run with the controller under test in place of
# the 'controller' component, at the sample period given to the harness (the plant's RK4
# step is the one its scenario sets); every case runs
# twice (the results must be the same bit for bit), the controller alone in its sandbox.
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
  reference_cpu_time_s: 1.0    # about what our TDC's process needs per case (measured: docs/validation.md):
                               # a controller that uses 20 times that of CPU, or spends as long asleep or
                               # blocked in its calls, and 60 s at least, is stopped (it hangs)
  criteria:
    cpu_time_max_s: 30         # the controller's process, as the kernel counts it: the load does not change it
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

# The same cases on the shipped vehicles (vehicles/*.yaml, docs/validation.md): each on the
# vehicle's plant FMU (UnderwaterVehicle_<vehicle>), with the controller told the vehicle's
# diag(M_RB) as its M_bar, ideal and (under 'thrusters') through Thrusters_<vehicle>. The
# helix is flown at a vehicle's pace: speed_scale k = 0.25 (0.5 m/s cruise) for the
# BlueROV2 Heavy and 0.5 (1 m/s) for the RexROV, about half what their thrusters can push
# them to in surge against their damping; the current scaled alike. The hydrodynamics x0.5
# and x1.5 cases stay the spheroid's (their values are its own).
# Thresholds: about three times what our TDCController achieves here (measured with this
# suite on 2026-12-13; in the comments: position max, rms; attitude max, rms; final
# position, attitude), like the spheroid's.
vehicles:
  spheroid:
    description: The paper's stand-in, the cases above as they are.
  bluerov2_heavy:
    cases: &bluerov2
      helix_nominal:     # TDC: 2.74e-3 m, 1.01e-3 m; 3.79e-3 rad, 1.38e-3 rad; 7.75e-4 m, 1.19e-3 rad
        set: &slow_bluerov2 ["reference.speed_scale=0.25"]
        criteria: &bluerov2_helix {position_error_max_m: 8.0e-3, position_error_rms_m: 3.0e-3, attitude_error_max_rad: 0.012,
                                   attitude_error_rms_rad: 4.5e-3, final_position_error_m: 3.0e-3, final_attitude_error_rad: 4.0e-3,
                                   tau_force_max_N: 200, tau_moment_max_Nm: 20}
      helix_current:     # TDC: 3.27e-3 m, 1.04e-3 m; 4.30e-3 rad, 1.44e-3 rad; 1.39e-3 m, 1.94e-3 rad
        set: ["reference.speed_scale=0.25", "plant.current=[0.17678, 0.17678, 0.0]"]
        criteria: *bluerov2_helix
      helix_noise:       # TDC: 4.92e-3 m, 2.72e-3 m; 6.51e-3 rad, 3.23e-3 rad; 3.14e-3 m, 2.64e-3 rad
        set: *slow_bluerov2
        criteria: {position_error_max_m: 0.015, position_error_rms_m: 8.0e-3, attitude_error_max_rad: 0.02,
                   attitude_error_rms_rad: 0.01, final_position_error_m: 0.01, final_attitude_error_rad: 8.0e-3,
                   tau_force_max_N: 200, tau_moment_max_Nm: 20}
      step_x: {criteria: {tau_force_max_N: 200, tau_moment_max_Nm: 20}}    # TDC: 3.84 s, no overshoot, 52 N
      step_z: {criteria: {tau_force_max_N: 250, tau_moment_max_Nm: 20}}    # TDC: 3.79 s, 78 N
      step_psi: {criteria: {tau_force_max_N: 200, tau_moment_max_Nm: 20}}  # TDC: 3.89 s, 0.62 N.m
    thrusters: *bluerov2  # TDC: the same to three digits: no thruster saturates in these cases
  rexrov:
    cases: &rexrov
      helix_nominal:     # TDC: 9.13e-4 m, 3.27e-4 m; 1.23e-3 rad, 4.44e-4 rad; 4.29e-4 m, 4.15e-4 rad
        set: &slow_rexrov ["reference.speed_scale=0.5"]
        criteria: &rexrov_helix {position_error_max_m: 3.5e-3, position_error_rms_m: 1.2e-3, attitude_error_max_rad: 5.0e-3,
                                 attitude_error_rms_rad: 1.8e-3, final_position_error_m: 1.5e-3, final_attitude_error_rad: 2.5e-3,
                                 tau_force_max_N: 20000, tau_moment_max_Nm: 10000}
      helix_current:     # TDC: 1.07e-3 m, 3.65e-4 m; 1.68e-3 rad, 5.92e-4 rad; 2.93e-4 m, 8.24e-4 rad
        set: ["reference.speed_scale=0.5", "plant.current=[0.35355, 0.35355, 0.0]"]
        criteria: *rexrov_helix
      helix_noise:       # TDC: 5.17e-3 m, 2.50e-3 m; 6.52e-3 rad, 2.85e-3 rad; 3.37e-3 m, 2.53e-3 rad
        set: *slow_rexrov
        criteria: {position_error_max_m: 0.015, position_error_rms_m: 7.5e-3, attitude_error_max_rad: 0.02,
                   attitude_error_rms_rad: 9.0e-3, final_position_error_m: 0.01, final_attitude_error_rad: 8.0e-3,
                   tau_force_max_N: 20000, tau_moment_max_Nm: 10000}
      step_x: {criteria: {tau_force_max_N: 20000, tau_moment_max_Nm: 10000}}    # TDC: 3.89 s, 5.5 kN
      step_z: {criteria: {tau_force_max_N: 30000, tau_moment_max_Nm: 10000}}    # TDC: 3.90 s, 11 kN (7.7 kN saturated)
      step_psi: {criteria: {tau_force_max_N: 20000, tau_moment_max_Nm: 10000}}  # TDC: 3.89 s, 1.6 kN.m
    thrusters: *rexrov   # TDC: within 15 % of the ideal runs; step_z saturates the vertical thrust (7.7 kN) and still settles in 3.84 s
