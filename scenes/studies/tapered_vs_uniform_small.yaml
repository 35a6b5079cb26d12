# The paper's "tapered body swims about 20 % faster" as a number with its
# interval, at small scale: both bodies swim one cycle at 4 Hz (the swim of
# scenes/default.yaml) in each of four small beds poured alike (seeds 1-4).
# Both bodies swim in the same four beds, so the difference is also taken
# paired by bed. About 25 min on 2 cores (docs/studies.md).
#   build/sandfish study scenes/studies/tapered_vs_uniform_small.yaml
name: tapered_vs_uniform_small
seeds: [1, 2, 3, 4]
stages:
  - name: beds
    scene: ../bed_swim_small.yaml
  - name: swims
    scene: ../default.yaml
    inputs: {bed.file: beds/bed.h5}
    grid: {swimmer.body: [uniform, tapered]}
compare:
  - {stage: swims, key: swimmer.body, a: tapered, b: uniform, paired: true}
  - {stage: swims, key: swimmer.body, a: tapered, b: uniform}
