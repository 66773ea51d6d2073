campaign: /work/main/scenarios/campaigns/sample_period_vs_gain.yaml
campaign_sha256: bba1424e5af48707f60014b60135ca3f31d0c79f80d71a4e813a02d6b17d41cb
base: /work/main/scenarios/paper/helix_lambda0.01.yaml
base_sha256: a2bf2a1288885ad0d59a3d8d1f608cd9950f87e23e790c283e57048e071e237b
definition:
  description: TDC on the paper's helix (32 s, nominal plant, no current or noise) for lambda from 0.005
    to 0.2 s against the natural frequency wn of the error dynamics from 0.5 to 24 rad/s (Kp = wn^2, Kd
    = 2 wn on every axis).
  base: ../paper/helix_lambda0.01.yaml
  grid:
    step:
    - 0.005
    - 0.01
    - 0.02
    - 0.05
    - 0.1
    - 0.2
    omega_n:
    - 0.5
    - 1.0
    - 1.5
    - 3.0
    - 6.0
    - 12.0
    - 24.0
  derive:
    controller.Kp: omega_n**2 * [1, 1, 1, 1, 1, 1]
    controller.Kd: 2 * omega_n * [1, 1, 1, 1, 1, 1]
  pass:
    position_error_max_m: 0.1
    attitude_error_max_rad: 0.1
  timeout: 600
runs: 42
grid_points: 42
samples_per_point: 1
plan_sha256: e940987bea1a1665f2b0e808fe62e538da169d717e9a99d53f7ea486294f2810
files:
  /work/main/build/fmus/HelixTrajectory.fmu: 4fdd24d9e6174b343fce358ad1661b3f3c9ed57f6de6ea6b3dce94786a10c293
  /work/main/build/fmus/NavigationSensors.fmu: 73a9f00aead50ea9202c73b10bc1bd7663b482868521dd71a439f41bec62b60c
  /work/main/build/fmus/TDCController.fmu: 1f773c01d9320007644f1eadc7899d4708f940fceae251cd3428e09dff2866f0
  /work/main/build/fmus/UnderwaterVehicle.fmu: 1d9256b6f1a889ae8e7790d17fb0a03247d623e657d6122658805209c4045fda
command: python orchestrate.py campaign scenarios/campaigns/sample_period_vs_gain.yaml --out docs/campaign-results/sample_period_vs_gain
  --overwrite --quiet
software:
  tdc-cosim: 0.1.0
  commit: b11a97ca1698f785f5b3b36bfc8b3646da15b95b
  uncommitted_changes: true
  python: 3.11.7
  numpy: 2.4.6
  fmpy: 0.3.32
  pythonfmu: 0.7.0
machine:
  system: Linux-6.18.44-fc-v1607-x86_64-with-glibc2.36
  cpus: 2
  executable: /work/main/.venv/bin/python
