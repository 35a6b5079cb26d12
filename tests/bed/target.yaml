# A small bed at a chosen interior volume fraction (tests/bed/test_target.py):
# 6 x 6 x 4 cm of the paper's mix (about 5,000 grains), poured from the
# dense lattice of scenes/bed_paper_fast.yaml, annealed to
# pour.target_volume_fraction (given on the command line) five times faster
# than the default anneal, rested 0.15 s.
kind: bed
threads: 1
time:
  steps_per_contact: 25  # 12.5 creeps past the tolerance (docs/physics.md)
container:
  size: [0.06, 0.06, 0.04]
pour:
  spacing: 1.02
  settle_speed: 0.02
  settle_quantile: 0.99
  relax_time: 0.15
  anneal_rate: 5  # the friction falls 0.005 a still millisecond (default 0.001)
output:
  thermo_interval: 0.1
