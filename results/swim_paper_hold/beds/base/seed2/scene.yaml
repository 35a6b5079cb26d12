# Run beds/base/seed2 of study 'paper' (/work/main/scenes/studies/paper.yaml), written by sandfish study.
# Run it alone with: sandfish run /work/main/runs/studies/paper/beds/base/seed2/scene.yaml
kind: bed
seed: 2
container:
  size: [0.35, 0.15, 0.10]
pour:
  volume_fraction: 0.60
  settle_speed: 0.05
  settle_quantile: 0.99
  relax_time: 0.02
  spacing: 1.02
  drop_speed: 1.0
  target_volume_fraction: 0.628
output:
  dir: /work/main/runs/studies/paper/beds/base/seed2
  thermo_interval: 0.01
  checkpoint_interval: 300
time:
  steps_per_contact: 25
name: paper/beds/base/seed2
