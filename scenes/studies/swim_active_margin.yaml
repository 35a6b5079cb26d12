# The active region's error against its run time: the regression swim with
# every grain integrated (active_margin 0) and with grains beyond 5, 10 and
# 20 mm of the body frozen, in eight beds (seeds 1-8), each compared with
# every grain integrated, paired by bed (docs/stability.md).
name: swim_active_margin
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
stages:
  - name: beds
    scene: ../../tests/golden/bed.yaml
  - name: swims
    scene: ../../tests/golden/swim.yaml
    inputs: {bed.file: beds/bed.h5}
    grid: {swimmer.active_margin: [0, 0.005, 0.01, 0.02]}
compare:
  - {stage: swims, key: swimmer.active_margin, a: 0.005, b: 0, paired: true}
  - {stage: swims, key: swimmer.active_margin, a: 0.01, b: 0, paired: true}
  - {stage: swims, key: swimmer.active_margin, a: 0.02, b: 0, paired: true}
