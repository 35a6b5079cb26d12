# The golden swim's ensemble (scripts/golden_swim.py runs it and writes
# tests/golden/swim_summary.json): the regression swim in twelve beds poured
# alike. The regression test's band is the ensemble mean +- 4 standard
# deviations, so any run of the same physics (another seed, or the same seed
# after a change of rounding, which decorrelates a chaotic swim within a
# cycle) falls inside it.
name: golden_ensemble
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]
stages:
  - name: beds
    scene: bed.yaml
  - name: swims
    scene: swim.yaml
    inputs: {bed.file: beds/bed.h5}
