# Run oscillate/frequency=1,amplitude=0.0159,duration=2.02/seed1 of study 'paper' (/work/main/scenes/studies/paper.yaml), written by sandfish study.
# Run it alone with: sandfish run {study}/oscillate/frequency=1,amplitude=0.0159,duration=2.02/seed1/scene.yaml
kind: drag
time:
  duration: 2.02
bed:
  file: {study}/beds/base/seed1/bed.h5
drag:
  rod: square_10cm
  depth: 0.076
  position: [0.175, 0.075, 0]
  motion: oscillate
  heading_deg: 90
  amplitude: 0.0159
  frequency: 1
  start_time: 0.02
  active_margin: 0.02
output:
  observables_interval: 0.0005
  thermo_interval: 0.01
  dir: {study}/oscillate/frequency=1,amplitude=0.0159,duration=2.02/seed1
seed: 1
name: paper/oscillate/frequency=1,amplitude=0.0159,duration=2.02/seed1
