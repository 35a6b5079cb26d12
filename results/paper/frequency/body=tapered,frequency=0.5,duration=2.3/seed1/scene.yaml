# Run frequency/body=tapered,frequency=0.5,duration=2.3/seed1 of study 'paper' (/work/main/scenes/studies/paper.yaml), written by sandfish study.
# Run it alone with: sandfish run {study}/frequency/body=tapered,frequency=0.5,duration=2.3/seed1/scene.yaml
kind: swim
time:
  duration: 2.3
bed:
  file: {study}/beds/base/seed1/bed.h5
swimmer:
  body: tapered
  a_over_lambda: 0.22
  frequency: 0.5
  position: [0.08, 0.075, 0]
  depth: 0.039
  actuation_start: 0.3
  coupling_substeps: 1
  active_margin: 0.02
output:
  observables_interval: 0.001
  thermo_interval: 0.01
  snapshot_interval: 0.05
  checkpoint_interval: 600
  dir: {study}/frequency/body=tapered,frequency=0.5,duration=2.3/seed1
seed: 1
name: paper/frequency/body=tapered,frequency=0.5,duration=2.3/seed1
