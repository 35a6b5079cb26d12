# The paper swim's settings against its cost (the performance issue, target 1;
# docs/stability.md): scenes/swim_uniform.yaml in four paper beds (seeds 1-4)
# with today's settings (50 steps per shortest contact, the multibody at
# every DEM step, grains beyond 2 cm frozen), with the cheaper settings the
# small-bed studies leave unresolved (25 steps per contact; the multibody
# every 2 DEM steps on averaged loads), and with every grain integrated
# (active_margin 0, the margin's own error at paper scale). Each is compared
# with today's, paired by bed: speed, head drag, power and the y_RMS profile
# must stay within the seeds' interval for a cheaper setting to become the
# default. Plan it first (many hours on 2 cores; it resumes, or use Slurm):
#   build/sandfish study scenes/studies/swim_paper_settings.yaml --dry-run
# Its beds and its swims at today's settings are the paper study's beds and
# uniform swims (scenes/studies/paper.yaml): where those have run, take them
#   build/sandfish study scenes/studies/swim_paper_settings.yaml --take-from runs/studies/paper
name: swim_paper_settings
seeds: [1, 2, 3, 4]
threads: 2
stages:
  - name: beds
    scene: ../bed_paper_fast.yaml
  - name: swims
    scene: ../swim_uniform.yaml
    inputs: {bed.file: beds/bed.h5}
    zip:
      time.steps_per_contact: [50, 25, 25, 50]
      swimmer.coupling_substeps: [1, 1, 2, 1]
      swimmer.active_margin: [0.02, 0.02, 0.02, 0]
compare:
  - {stage: swims, key: time.steps_per_contact, a: 25, b: 50, paired: true}
  - {stage: swims, key: swimmer.coupling_substeps, a: 2, b: 1, paired: true}
  - {stage: swims, key: swimmer.active_margin, a: 0.02, b: 0, paired: true}
