# The multibody coupling's error against its run time: the regression swim
# with the multibody stepped every 1 (the reference), 2, 5 and 10 DEM steps
# on the averaged grain loads (swimmer.coupling_substeps), in eight beds
# (seeds 1-8), each compared with every step, paired by bed
# (docs/stability.md).
name: swim_coupling
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
stages:
  - name: beds
    scene: ../../tests/golden/bed.yaml
  - name: swims
    scene: ../../tests/golden/swim.yaml
    inputs: {bed.file: beds/bed.h5}
    grid: {swimmer.coupling_substeps: [1, 2, 5, 10]}
compare:
  - {stage: swims, key: swimmer.coupling_substeps, a: 2, b: 1, paired: true}
  - {stage: swims, key: swimmer.coupling_substeps, a: 5, b: 1, paired: true}
  - {stage: swims, key: swimmer.coupling_substeps, a: 10, b: 1, paired: true}
