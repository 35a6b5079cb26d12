# A small bed on its own: pour and settle a 10 x 6 x 4 cm bed of the
# paper's grain mix (about 8,300 grains), then measure it (volume fraction,
# coordination number, pressure against depth) and write bed.h5.
# About 3 minutes on 2 cores.
kind: bed
seed: 1
container:
  size: [0.10, 0.06, 0.04]
pour:
  settle_speed: 0.01
  relax_time: 0.02
output:
  dir: runs/bed_demo
  thermo_interval: 0.02
