# Run swims/actuation_start=0.1,duration=0.85/seed4 of study 'swim_paper_hold' (/work/main/scenes/studies/swim_paper_hold.yaml), written by sandfish study.
# Run it alone with: sandfish run {study}/swims/actuation_start=0.1,duration=0.85/seed4/scene.yaml
kind: swim
time:
  duration: 0.85
bed:
  file: {study}/beds/base/seed4/bed.h5
swimmer:
  body: uniform
  a_over_lambda: 0.22
  frequency: 4.0
  position: [0.08, 0.075, 0]
  depth: 0.039
  actuation_start: 0.1
  coupling_substeps: 1
  active_margin: 0.02
output:
  observables_interval: 0.001
  thermo_interval: 0.01
  snapshot_interval: 0.05
  checkpoint_interval: 600
  dir: {study}/swims/actuation_start=0.1,duration=0.85/seed4
seed: 4
name: swim_paper_hold/swims/actuation_start=0.1,duration=0.85/seed4
