# The tapered sandfish swimming in the small bed (run scenes/bed_swim_small.yaml
# first): top 1.5 cm under the surface, A/lambda = 0.22, f = 4 Hz, 0.1 s of
# settling with the body held, then two cycles. The multibody steps every 10
# DEM steps with the averaged grain loads (swimmer.coupling_substeps).
kind: swim
time:
  duration: 0.6
bed:
  file: ../runs/bed_swim_small/bed.h5
swimmer:
  body: tapered
  a_over_lambda: 0.22
  frequency: 4.0
  position: [0.02, 0.035, 0]
  depth: 0.015
  actuation_start: 0.1
  coupling_substeps: 10
output:
  observables_interval: 0.002
  thermo_interval: 0.02
  snapshot_interval: 0.05
