# The paper's closed loop (section 4): helix reference, navigation sensors, time-delay
# controller, vehicle. Each paper scenario extends this file and states what differs.
# Stand-ins: the vehicle is the prolate spheroid of docs/plant.md (the paper's vehicle,
# Spangelo and Egeland 1994, is not tabulated in its text).
description: >-
  Paper base: TDC (Kp = 2.25, Kd = 3, M_bar = diag of M_RB) on the reference vehicle
  (stand-in prolate spheroid) tracking the helix for 32 s; plant RK4 at 0.01 s.
start_time: 0.0
stop_time: 32.0
step: 0.01            # lambda: the macro step, and so the controller sample period (set by the master)
algorithm: gauss-seidel
# a Jacobi master (libcosim, any SSP master) delays the acceleration by three samples on its
# way through the sensors: the TDC then pairs it with the command of three samples ago
for_jacobi: [algorithm=jacobi, controller.delay_samples=3]
order: [reference, sensors, controller, plant]
seed: 1
components:
  reference:
    fmu: ../../build/fmus/HelixTrajectory.fmu
  sensors:
    fmu: ../../build/fmus/NavigationSensors.fmu
  controller:
    fmu: ../../build/fmus/TDCController.fmu
    parameters:
      Kp: [2.25, 2.25, 2.25, 2.25, 2.25, 2.25]
      Kd: [3.0, 3.0, 3.0, 3.0, 3.0, 3.0]
  plant:
    fmu: ../../build/fmus/UnderwaterVehicle.fmu
    parameters:
      h: 0.01
      eta0: [10.0, 0.0, 0.0, 0.0, 0.0, 1.5707963267948966]   # the reference at t = 0
connections:
  - plant.eta -> sensors.eta_true
  - plant.eta_dot -> sensors.eta_dot_true
  - plant.eta_ddot -> sensors.eta_ddot_true
  - sensors.eta -> controller.eta
  - sensors.eta_dot -> controller.eta_dot
  - sensors.eta_ddot -> controller.eta_ddot
  - reference.eta_ref -> controller.eta_ref
  - reference.eta_ref_dot -> controller.eta_ref_dot
  - reference.eta_ref_ddot -> controller.eta_ref_ddot
  - controller.tau -> plant.tau
metrics:
  actual: plant.eta
  reference: reference.eta_ref
  command: controller.tau
