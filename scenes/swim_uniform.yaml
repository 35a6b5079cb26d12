# The paper's swimming run, uniform body: the 35 x 15 x 10 cm bed (run
# scenes/bed_paper.yaml first), top 3.9 cm below the surface, A/lambda = 0.22,
# f = 4 Hz, 0.3 s of settling with the body held, then three cycles.
# Multibody coupled at every DEM step; grains more than 2 cm from the body's
# bounding box are frozen (swimmer.active_margin).
kind: swim
time:
  duration: 1.05
bed:
  file: ../runs/bed_paper/bed.h5
swimmer:
  body: uniform
  a_over_lambda: 0.22
  frequency: 4.0
  position: [0.08, 0.075, 0]
  depth: 0.039
  actuation_start: 0.3
  coupling_substeps: 1
  active_margin: 0.02  # grains beyond 2 cm of the body frozen (error: docs/physics.md)
output:
  observables_interval: 0.001
  thermo_interval: 0.01
  snapshot_interval: 0.05
  checkpoint_interval: 600
