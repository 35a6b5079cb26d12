# A cause test for docs/paper.md, Fig. 9 (rows head_taper, speed_taper): is
# the tapered head's saving over the blunt head (a third in our swims, 18 %
# in the paper's) set by how easily grains slide along its inclined faces?
# The tapered body's head as a rod (scenes/drag_head_wedge.yaml) and the
# blunt block of the same size (drag_head_blunt.yaml), each pushed along its
# axis at the swim's depth through the paper beds, at the default friction
# regularisation (slip_kappa 0.1) and at 1 (the slip below the Coulomb limit
# removed within a step: more friction at small slip, docs/physics.md). If
# the faces' sliding sets the saving, the wedge's drag rises with kappa more
# than the blunt block's. The beds are the paper study's; take them:
#   build/sandfish study scenes/studies/head_taper.yaml --take-from runs/studies/paper
# About 20 min on 2 cores with the beds taken (8 drags of 2-3 min).
name: head_taper
seeds: [1, 2]
threads: 2
stages:
  - name: beds
    scene: ../bed_paper_fast.yaml
  - name: wedge
    scene: ../drag_head_wedge.yaml
    inputs: {bed.file: beds/bed.h5}
    grid: {material.slip_kappa: [0.1, 1.0]}
  - name: blunt
    scene: ../drag_head_blunt.yaml
    inputs: {bed.file: beds/bed.h5}
    grid: {material.slip_kappa: [0.1, 1.0]}
compare:
  - {stage: wedge, key: material.slip_kappa, a: 1.0, b: 0.1, paired: true}
  - {stage: blunt, key: material.slip_kappa, a: 1.0, b: 0.1, paired: true}
