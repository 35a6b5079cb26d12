# Run swims/body=uniform,a_over_lambda=0.22,incline_deg=0,depth=0.039,duration=1.05/seed1 of study 'paper' (/work/main/scenes/studies/paper.yaml), written by sandfish study.
# Run it alone with: sandfish run /work/main/runs/studies/paper/swims/body=uniform,a_over_lambda=0.22,incline_deg=0,depth=0.039,duration=1.05/seed1/scene.yaml
kind: swim
time:
  duration: 1.05
bed:
  file: /work/main/runs/studies/paper/beds/base/seed1/bed.h5
swimmer:
  body: uniform
  a_over_lambda: 0.22
  frequency: 4.0
  position: [0.08, 0.075, 0]
  depth: 0.039
  actuation_start: 0.3
  coupling_substeps: 1
  active_margin: 0.02
  incline_deg: 0
output:
  observables_interval: 0.001
  thermo_interval: 0.01
  snapshot_interval: 0.05
  checkpoint_interval: 600
  dir: /work/main/runs/studies/paper/swims/body=uniform,a_over_lambda=0.22,incline_deg=0,depth=0.039,duration=1.05/seed1
seed: 1
name: paper/swims/body=uniform,a_over_lambda=0.22,incline_deg=0,depth=0.039,duration=1.05/seed1
