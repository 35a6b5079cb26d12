# A cause test for docs/paper.md, Fig. 9 (rows head_taper, speed_taper): the
# tapered head saves a third of the blunt head's drag in our swims, 18 % in
# the paper's. Is that saving the heads' shapes, or the swim? The tapered
# body's head as a rod (scenes/drag_head_wedge.yaml: a 2 cm wedge, 1.6 ->
# 0.2 cm) and the blunt block of the same size (drag_head_blunt.yaml), each
# pushed along its axis at the swim's depth (3.9 cm) through two paper beds,
# at 0.1 m/s and at 0.2 m/s (the swimming head's mean speed): the blunt
# cap's head-on force grows with speed (docs/drag.md, a rate law), the faces'
# sliding barely does. The beds are the paper study's; take them:
#   build/sandfish study scenes/studies/head_taper.yaml --take-from runs/studies/paper
# About 12 min on 2 cores with the beds taken (8 drags of 1.3-1.6 min).
name: head_taper
seeds: [1, 2]
threads: 2
stages:
  - name: beds
    scene: ../bed_paper_fast.yaml
  - name: wedge
    scene: ../drag_head_wedge.yaml
    inputs: {bed.file: beds/bed.h5}
    grid: {drag.speed: [0.1, 0.2]}
  - name: blunt
    scene: ../drag_head_blunt.yaml
    inputs: {bed.file: beds/bed.h5}
    grid: {drag.speed: [0.1, 0.2]}
compare:
  - {stage: wedge, key: drag.speed, a: 0.2, b: 0.1, paired: true}
  - {stage: blunt, key: drag.speed, a: 0.2, b: 0.1, paired: true}
