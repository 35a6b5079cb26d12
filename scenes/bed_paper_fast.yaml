# The paper's bed (scenes/bed_paper.yaml: 181,400 grains, container fill
# 0.60) in a fraction of the time: the lattice starts denser (spacing 1.02
# largest diameters: a shorter fall), the pour takes 25 steps per shortest
# contact instead of 50, and the bed is then brought to the slow pour's
# interior volume fraction, 0.628, by lowering the friction (the loose pour
# lands at 0.624; docs/physics.md, 'A fast bed'). Written to
# runs/bed_paper_fast/bed.h5; about 8 minutes on 2 cores.
base: bed_paper.yaml
time:
  steps_per_contact: 25
pour:
  spacing: 1.02
  settle_speed: 0.05    # the anneal and the rest settle it further
  settle_quantile: 0.99
  target_volume_fraction: 0.628
output:
  dir: runs/bed_paper_fast
