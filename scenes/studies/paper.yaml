# The paper reproduced (issue 17): the runs behind every figure and number of
# Ding et al. 2012 that a simulation gives, as one study. Four paper beds
# (seeds 1-4) at the natural pour (interior phi 0.628, container fill 0.60,
# the reading of the paper's 0.60 that its law holds: docs/physics.md);
# ensembles in all four, the costly sweeps in seed 1's bed (as the paper's
# Fig. 12, error bars from the fluctuations within a run). Plan it first, run
# it in pieces (it resumes), or submit it to Slurm:
#   build/sandfish study scenes/studies/paper.yaml --dry-run
# (120 runs, about 18 hours on 2 cores of the AVX2 host of docs/benchmark.md,
# 22 minutes a paper swim). Then the figure-by-figure comparison,
# docs/paper.md (the paper's value, ours as mean and 95 % interval over the
# beds, a verdict, the figures), at any point of the study (items not yet
# run say so):
#   /usr/bin/python3 scripts/paper_report.py runs/studies/paper
# The beds are those of paper_beds.yaml (same scene and seeds), and so are
# its rods at 0 and 90 degrees: take them instead of running them again with
#   build/sandfish study scenes/studies/paper.yaml --take-from runs/studies/paper_beds
# (hard links; docs/studies.md).
name: paper
seeds: [1, 2, 3, 4]
threads: 2
stages:
  - name: beds
    scene: ../bed_paper_fast.yaml
  # Figs. 3-5, 9-11 (both bodies at the paper's gait, A/lambda = 0.22,
  # 4 Hz), Figs. 6-7 (the uniform body also at A/lambda = 0.05), Fig. 5C (the
  # tapered body at 0.16 entering at 22 degrees).
  - name: swims
    scene: ../swim_uniform.yaml
    inputs: {bed.file: beds/bed.h5}
    # The 22-degree entry (Fig. 5C) sinks 0.37 m per metre swum: from the
    # paper depth its snout reaches the floor of the 9.7 cm bed 0.04 s after
    # actuation. It starts with its tail's top 1 cm deep and swims one cycle,
    # which ends with the snout about 1.5 cm above the floor (docs/swimming.md,
    # 'The inclined swim').
    zip:
      swimmer.body: [uniform, tapered, uniform, tapered]
      swimmer.a_over_lambda: [0.22, 0.22, 0.05, 0.16]
      swimmer.incline_deg: [0, 0, 0, 22]
      swimmer.depth: [0.039, 0.039, 0.039, 0.01]
      time.duration: [1.05, 1.05, 1.05, 0.56]
  # Figs. 6-7: the empirical force laws (Table 2) along each swim's own
  # kinematics, segment by segment beside the DEM's forces.
  - name: rft_along
    scene: ../rft_along_uniform.yaml
    inputs: {rft.kinematics: swims/run.h5}
    zip:
      swimmer.body: [uniform, tapered, uniform, tapered]
      swimmer.a_over_lambda: [0.22, 0.22, 0.05, 0.16]
      swimmer.incline_deg: [0, 0, 0, 22]
  # Fig. 3 and speed against A/lambda: RFT, forward balance and 3-DOF.
  - name: rft
    scene: ../rft_uniform.yaml
    per_seed: false
    grid:
      swimmer.body: [uniform, tapered]
      rft.model: [forward, 3dof]
      swimmer.a_over_lambda: [0.05, 0.1, 0.16, 0.2, 0.22, 0.25, 0.3, 0.4]
  # Speed against A/lambda in the DEM (the optimum near 0.2), in one bed;
  # 0.05 and 0.22 are in `swims`, in all four.
  - name: amplitude
    scene: ../swim_uniform.yaml
    inputs: {bed.file: beds/bed.h5}
    seeds: [1]
    grid: {swimmer.a_over_lambda: [0.1, 0.16, 0.3, 0.4]}
  # Fig. 12 and Table 3: actuator power against frequency for both bodies,
  # about 1 s of swimming each (whole cycles after 0.3 s held), in one bed;
  # 4 Hz is in `swims`.
  - name: frequency
    scene: ../swim_uniform.yaml
    inputs: {bed.file: beds/bed.h5}
    seeds: [1]
    grid: {swimmer.body: [uniform, tapered]}
    zip:
      swimmer.frequency: [0.5, 1, 2, 3]
      time.duration: [2.3, 1.3, 1.3, 1.3]
  # Table 2 and Fig. 2: the square rod dragged at seven angles, in every bed
  # (the force laws refitted per bed).
  - name: rods
    scene: ../drag_rod.yaml
    inputs: {bed.file: beds/bed.h5}
    grid: {drag.angle_deg: [0, 15, 30, 45, 60, 75, 90]}
  # Fig. 8: the oscillating rod at the amplitude of A/lambda = 0.22, at 4 and
  # 1 Hz, and at a smaller amplitude.
  - name: oscillate
    scene: ../drag_oscillate.yaml
    inputs: {bed.file: beds/bed.h5}
    seeds: [1]
    zip:
      drag.frequency: [4, 1, 4]
      drag.amplitude: [0.0159, 0.0159, 0.002]
      time.duration: [0.52, 2.02, 0.52]
  # A cause test (docs/paper.md, Fig. 4): the uniform swim at the paper's
  # gait in denser beds (annealed to interior 0.636, as paper_beds.yaml's
  # beds_dense), paired bed by bed with the natural beds' swims, to see how
  # the forward-speed oscillation, the speed and the head drag follow phi.
  - name: beds_dense
    scene: ../bed_paper_fast.yaml
    set: {pour.target_volume_fraction: 0.636}
  - name: swims_dense
    scene: ../swim_uniform.yaml
    inputs: {bed.file: beds_dense/bed.h5}
  # A cause test (docs/paper.md, Fig. 5, row ymin0_T16): the tapered body at
  # A/lambda = 0.16 swimming one cycle in the horizontal plane at the paper
  # depth, in one bed. Beside the tapered body at 0.22 (level, three cycles)
  # and at 0.16 entering at 22 degrees (one cycle), it splits the inclined
  # swim's tail-half y_RMS minimum into what the amplitude and what the
  # incline move.
  - name: swims_level
    scene: ../swim_uniform.yaml
    inputs: {bed.file: beds/bed.h5}
    seeds: [1]
    set: {swimmer.body: tapered, swimmer.a_over_lambda: 0.16, time.duration: 0.56}
compare:
  - {stage: swims, key: swimmer.body, a: tapered, b: uniform, paired: true}
  - {stage: swims, key: swimmer.a_over_lambda, a: 0.05, b: 0.22, paired: true}
