# The paper swim's hold against its cost (the performance issue, target 1;
# docs/stability.md, 'The hold'): scenes/swim_uniform.yaml in the four paper
# beds (seeds 1-4) with the paper's 0.3 s of settling before actuation
# (today's) and with 0.1 s, the same three cycles after it. The hold is 29 %
# of the swim's steps. Compared with today's, paired by bed: speed, head
# drag, power and the y_RMS profile must stay within the seeds' interval for
# the shorter hold to become the default. Its beds and its swims at today's
# settings are those of swim_paper_settings.yaml (and so of the paper
# study); take them from its archive or its run folder:
#   build/sandfish study scenes/studies/swim_paper_hold.yaml --take-from results/swim_paper_settings
# then judge it:
#   /usr/bin/python3 scripts/settings_verdict.py runs/studies/swim_paper_hold
name: swim_paper_hold
seeds: [1, 2, 3, 4]
threads: 2
stages:
  - name: beds
    scene: ../bed_paper_fast.yaml
  - name: swims
    scene: ../swim_uniform.yaml
    inputs: {bed.file: beds/bed.h5}
    zip:
      swimmer.actuation_start: [0.3, 0.1]
      time.duration: [1.05, 0.85]
compare:
  - {stage: swims, key: swimmer.actuation_start, a: 0.1, b: 0.3, paired: true}
