# A small bed for the small swimming scenes: 18 x 7 x 5 cm of the paper's
# grain mix (about 21,800 grains), poured, settled and written to
# runs/bed_swim_small/bed.h5. Run it once before scenes/swim_*_small.yaml.
kind: bed
seed: 1
container:
  size: [0.18, 0.07, 0.05]
pour:
  settle_speed: 0.02
  settle_quantile: 0.999  # all but ~22 surface rollers
  relax_time: 0.02
output:
  dir: runs/bed_swim_small
  thermo_interval: 0.02
