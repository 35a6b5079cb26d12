# Rod drag in the paper's bed (run scenes/bed_paper.yaml first): the square
# 1.6 x 1.6 x 4 cm rod with its axis 7.6 cm deep, dragged at 0.1 m/s at
# angle psi to its axis (90 = broadside) for 2 cm after 0.02 s held; the
# steady force is the mean over the second half of the path. The experiments
# (Fig. 2 / Table 2, depth series) run this scene through
# scripts/drag_experiments.py with --set drag.angle_deg=... etc.
kind: drag
time:
  duration: 0.22
bed:
  file: ../runs/bed_paper/bed.h5
drag:
  rod: square_4cm
  depth: 0.076
  position: [0.10, 0.075, 0]
  motion: constant
  speed: 0.1
  angle_deg: 90
  start_time: 0.02
  average_from: 0.5
  active_margin: 0.02
output:
  observables_interval: 0.001
  thermo_interval: 0.01
