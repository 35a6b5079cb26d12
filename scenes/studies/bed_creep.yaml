# Which packings does the working law hold still? The 6 x 6 x 4 cm bed of
# tests/bed/target.yaml (5,000 grains of the paper's mix) deposited at the
# paper's friction (0.1) and at 0.5 (interior 0.58-0.59), then rested for
# 1 s under mu_pp = 0.1: with the paper law at three regularisations
# (slip_kappa 0.1, 0.3, 1) and with hertz_mindlin (tangential springs:
# true static friction). The rest's log of the interior volume fraction
# (bed.rest_volume_fraction) is the creep (docs/physics.md, 'Preparing a bed
# at a chosen packing'). About 8 min on 2 cores.
#   build/sandfish study scenes/studies/bed_creep.yaml
name: bed_creep
seeds: [1]
threads: 1
jobs: 2
stages:
  - name: beds
    scene: ../../tests/bed/target.yaml
    set: {pour.relax_time: 1.0}
    zip:
      material.contact_law: [paper, paper, paper, hertz_mindlin]
      material.slip_kappa: [0.1, 0.3, 1.0, 0.1]
    grid:
      pour.preparation_friction: [0.1, 0.5]
