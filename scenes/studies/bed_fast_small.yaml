# Is a fast-prepared bed the same bed? The small swimming bed
# (scenes/bed_swim_small.yaml, 21,800 grains) prepared three ways in four
# seeds: the default pour (lattice spacing 1.15 largest diameters, 50 steps
# per shortest contact); the fast pour (spacing 1.02: a shorter fall; 25
# steps per contact), which lands looser; the fast pour thrown down at 0.5
# and 1 m/s (the longer fall's impacts); the fast pour annealed to the
# default's interior volume fraction, 0.628; and the fast pour thrown at
# 1 m/s and annealed to 0.628, as scenes/bed_paper_fast.yaml does. The bed
# stages give the interior volume fraction, coordination, pressure profile
# and contact-force distribution; the drag stages the drag on the paper's
# square rod (4 cm, broadside, 0.1 m/s) with its axis 2.5 cm deep, the depth
# this 5 cm bed allows (docs/physics.md, 'A fast bed'). About 40 min on 2
# cores; scripts/bed_figures.py draws it.
#   build/sandfish study scenes/studies/bed_fast_small.yaml
name: bed_fast_small
seeds: [1, 2, 3, 4]
threads: 1
jobs: 2
stages:
  - name: beds_default
    scene: ../bed_swim_small.yaml
    set: {pour.spacing: 1.15, time.steps_per_contact: 50}  # the defaults, said
  - name: beds_fast
    scene: ../bed_swim_small.yaml
    set: {pour.spacing: 1.02, time.steps_per_contact: 25}
  - name: beds_fast_annealed
    scene: ../bed_swim_small.yaml
    set:
      pour.spacing: 1.02
      time.steps_per_contact: 25
      pour.settle_speed: 0.05
      pour.settle_quantile: 0.99
      pour.target_volume_fraction: 0.628
  - name: beds_fast_thrown
    scene: ../bed_swim_small.yaml
    set: {pour.spacing: 1.02, time.steps_per_contact: 25}
    grid: {pour.drop_speed: [0.5, 1.0]}
  - name: beds_fast_thrown_annealed  # scenes/bed_paper_fast.yaml's protocol
    scene: ../bed_swim_small.yaml
    set:
      pour.spacing: 1.02
      pour.drop_speed: 1.0
      time.steps_per_contact: 25
      pour.settle_speed: 0.05
      pour.settle_quantile: 0.99
      pour.target_volume_fraction: 0.628
  - name: drags_default
    scene: ../drag_rod.yaml
    inputs: {bed.file: beds_default/bed.h5}
    set: &drag {drag.depth: 0.025, drag.position: [0.06, 0.035, 0]}
  - name: drags_fast_annealed
    scene: ../drag_rod.yaml
    inputs: {bed.file: beds_fast_annealed/bed.h5}
    set: *drag
  - name: drags_fast_thrown_annealed
    scene: ../drag_rod.yaml
    inputs: {bed.file: beds_fast_thrown_annealed/bed.h5}
    set: *drag
