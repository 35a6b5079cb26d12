# How much the friction regularisation weighs (docs/physics.md, 'Friction
# regularisation'): the paper's square rod (4 cm, axis 7.6 cm deep, 0.1 m/s)
# dragged broadside (90 deg) and along its axis (0 deg) through one fast
# paper bed (scenes/bed_paper_fast.yaml, prepared at the default slip_kappa
# 0.1) with slip_kappa 0.1 and 1 during the drag: the same bed, two
# regularisations of Coulomb friction at vanishing slip (1: the slip below
# the Coulomb limit removed within one step, the closest this law comes to
# static friction). About 25 min on 2 cores (the bed 9, each drag 3-5).
#   build/sandfish study scenes/studies/slip_kappa.yaml
name: slip_kappa
seeds: [1]
threads: 2
stages:
  - name: beds
    scene: ../bed_paper_fast.yaml
  - name: drags
    scene: ../drag_rod.yaml
    inputs: {bed.file: beds/bed.h5}
    grid:
      drag.angle_deg: [90, 0]
      material.slip_kappa: [0.1, 1.0]
compare:
  - {stage: drags, key: material.slip_kappa, a: 1.0, b: 0.1}
