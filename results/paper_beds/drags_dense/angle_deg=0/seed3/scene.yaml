# Run drags_dense/angle_deg=0/seed3 of study 'paper_beds' (/work/main/scenes/studies/paper_beds.yaml), written by sandfish study.
# Run it alone with: sandfish run {study}/drags_dense/angle_deg=0/seed3/scene.yaml
kind: drag
time:
  duration: 0.22
bed:
  file: {study}/beds_dense/base/seed3/bed.h5
drag:
  rod: square_4cm
  depth: 0.076
  position: [0.10, 0.075, 0]
  motion: constant
  speed: 0.1
  angle_deg: 0
  start_time: 0.02
  average_from: 0.5
  active_margin: 0.02
output:
  observables_interval: 0.001
  thermo_interval: 0.01
  dir: {study}/drags_dense/angle_deg=0/seed3
seed: 3
name: paper_beds/drags_dense/angle_deg=0/seed3
