# The paper's bed: 35 x 15 x 10 cm container, 50:50 mix of 3.0 and 3.4 mm
# glass beads, as many grains as fill the container at volume fraction 0.60
# (about 181,400). Poured from a loose lattice, settled until the fastest
# grain is below 1 cm/s, measured, and written to runs/bed_paper/bed.h5 for
# the swimming and drag scenes. Checkpoints every 5 minutes; an interrupted
# preparation continues with `sandfish run scenes/bed_paper.yaml --resume`.
kind: bed
seed: 1
container:
  size: [0.35, 0.15, 0.10]
pour:
  volume_fraction: 0.60
  settle_speed: 0.01
  settle_quantile: 0.999  # all but ~180 surface rollers
  relax_time: 0.02
output:
  dir: runs/bed_paper
  thermo_interval: 0.01
  checkpoint_interval: 300
