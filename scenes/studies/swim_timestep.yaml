# The swim's error against its run time under chaos (docs/stability.md): the
# regression swim (tests/golden/swim.yaml, one cycle at 8 Hz in a 3,600-grain
# bed) at 12.5, 25 (the default), 50 and 100 steps per shortest contact, in
# eight beds (seeds 1-8). Each coarser step is compared with the finest,
# paired by bed: the ensemble mean's deviation with its interval, beside the
# wall time (report.md; scripts/convergence_study.py draws it).
name: swim_timestep
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
stages:
  - name: beds
    scene: ../../tests/golden/bed.yaml
  - name: swims
    scene: ../../tests/golden/swim.yaml
    inputs: {bed.file: beds/bed.h5}
    grid: {time.steps_per_contact: [12.5, 25, 50, 100]}
compare:
  - {stage: swims, key: time.steps_per_contact, a: 12.5, b: 100, paired: true}
  - {stage: swims, key: time.steps_per_contact, a: 25, b: 100, paired: true}
  - {stage: swims, key: time.steps_per_contact, a: 50, b: 100, paired: true}
