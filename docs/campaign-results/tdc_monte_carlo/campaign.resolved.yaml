campaign: /work/main/scenarios/campaigns/tdc_monte_carlo.yaml
campaign_sha256: e345e49c37c2b4287021805c6daa68af86cdd3bd182a275510117ad37178994a
base: /work/main/scenarios/paper/helix_lambda0.1_current_noise.yaml
base_sha256: e81d4a1cc71eab72cbfc6a611dc443d2de7b67cccdc6eb4d25f21c173c660ac7
definition:
  description: TDC on the paper's helix (32 s) with the plant's added mass and its damping (linear and
    quadratic) each scaled by a factor uniform in [0.5, 1.5], an ocean current of speed uniform in [0,
    1] m/s in a direction uniform over the horizontal plane, and Table 1's sensor noise with a fresh seed
    per run; 100 draws at lambda = 0.01 s and at 0.1 s.
  base: ../paper/helix_lambda0.1_current_noise.yaml
  seed: 2026
  grid:
    step:
    - 0.01
    - 0.1
  monte_carlo:
    samples: 100
    draws:
      added_mass_scale:
        uniform:
        - 0.5
        - 1.5
      damping_scale:
        uniform:
        - 0.5
        - 1.5
      current_speed:
        uniform:
        - 0.0
        - 1.0
      current_direction:
        uniform:
        - -pi
        - pi
      seed:
        integers:
        - 1
        - 2147483647
  derive:
    plant.added_mass: added_mass_scale * nominal('plant.added_mass')
    plant.D_lin: damping_scale * nominal('plant.D_lin')
    plant.D_quad: damping_scale * nominal('plant.D_quad')
    plant.current:
    - current_speed * cos(current_direction)
    - current_speed * sin(current_direction)
    - 0
  pass:
    position_error_max_m: 0.05
    attitude_error_max_rad: 0.05
  timeout: 600
runs: 200
grid_points: 2
samples_per_point: 100
plan_sha256: 4a2b035e5854943e9c0108c147c5094e5253cf9af2b7ba8a3d81f75ce22395d2
files:
  /work/main/build/fmus/HelixTrajectory.fmu: 4fdd24d9e6174b343fce358ad1661b3f3c9ed57f6de6ea6b3dce94786a10c293
  /work/main/build/fmus/NavigationSensors.fmu: 73a9f00aead50ea9202c73b10bc1bd7663b482868521dd71a439f41bec62b60c
  /work/main/build/fmus/TDCController.fmu: 1f773c01d9320007644f1eadc7899d4708f940fceae251cd3428e09dff2866f0
  /work/main/build/fmus/UnderwaterVehicle.fmu: 1d9256b6f1a889ae8e7790d17fb0a03247d623e657d6122658805209c4045fda
command: python orchestrate.py campaign scenarios/campaigns/tdc_monte_carlo.yaml --out docs/campaign-results/tdc_monte_carlo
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
