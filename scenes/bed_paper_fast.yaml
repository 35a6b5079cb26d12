# The paper's bed (scenes/bed_paper.yaml: 181,469 grains, container fill
# 0.60) in a third of the time: the lattice starts denser (spacing 1.02
# largest diameters: a shorter fall) and is thrown down at 1 m/s (the impacts
# of the longer fall, which compact the bed), the pour takes 25 steps per
# shortest contact instead of 50, and the bed, landed at about 0.625, is
# brought to the slow pour's interior volume fraction, 0.628, by lowering
# the friction (docs/physics.md, 'A fast bed'). Written to
# runs/bed_paper_fast/bed.h5; about 9 minutes on 2 cores.
base: bed_paper.yaml
time:
  steps_per_contact: 25
pour:
  spacing: 1.02
  drop_speed: 1.0
  settle_speed: 0.05    # the anneal and the rest settle it further
  settle_quantile: 0.99
  target_volume_fraction: 0.628
output:
  dir: runs/bed_paper_fast
