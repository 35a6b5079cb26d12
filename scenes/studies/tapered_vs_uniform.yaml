# The paper's comparison of the two bodies at its own scale: four paper beds
# (scenes/bed_paper_fast.yaml, seeds 1-4; the paper averages four; the fast
# bed is the slow pour's bed in a third of the time: docs/physics.md), and in each
# the uniform and the tapered body swimming three cycles at 4 Hz after 0.3 s
# held (scenes/swim_uniform.yaml). Plan it first:
#   build/sandfish study scenes/studies/tapered_vs_uniform.yaml --dry-run
# (about 40 min of beds and 3 h of swims on 2 cores with today's engine).
name: tapered_vs_uniform
seeds: [1, 2, 3, 4]
threads: 2
stages:
  - name: beds
    scene: ../bed_paper_fast.yaml  # docs/physics.md, 'A fast bed'
  - name: swims
    scene: ../swim_uniform.yaml
    inputs: {bed.file: beds/bed.h5}
    grid: {swimmer.body: [uniform, tapered]}
compare:
  - {stage: swims, key: swimmer.body, a: tapered, b: uniform, paired: true}
  - {stage: swims, key: swimmer.body, a: tapered, b: uniform}
