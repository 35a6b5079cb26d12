# The oscillating rod of paper Fig. 8 in the paper's bed (run
# scenes/bed_paper.yaml first): the 1.6 x 1.6 x 10 cm rod, axis along x and
# 7.6 cm deep, oscillating along y, y = A sin(2 pi f t), A = 1.59 cm, f = 4 Hz,
# two cycles after 0.02 s held. The summary gives the steady lateral force of
# each half-cycle and the fraction of the half-cycle it takes to reach 90 % of
# it (paper: about 1/5 at this amplitude). Other cases: --set
# drag.frequency=1 (time.duration=2.02), drag.amplitude=0.002.
kind: drag
time:
  duration: 0.52
bed:
  file: ../runs/bed_paper/bed.h5
drag:
  rod: square_10cm
  depth: 0.076
  position: [0.175, 0.075, 0]
  motion: oscillate
  heading_deg: 90
  amplitude: 0.0159
  frequency: 4
  start_time: 0.02
  active_margin: 0.02
output:
  observables_interval: 0.0005
  thermo_interval: 0.01
