# Speed against A/lambda (the paper: an optimum near 0.2), uniform body, at
# the paper's scale in four beds (seeds 1-4), three cycles at 4 Hz each;
# RFT's prediction for the same gaits is one `rft` scene per point (the
# stage rft, 0.2 s each). Plan:
#   build/sandfish study scenes/studies/speed_vs_amplitude.yaml --dry-run
name: speed_vs_amplitude
seeds: [1, 2, 3, 4]
threads: 2
stages:
  - name: rft
    scene: ../rft_uniform.yaml
    per_seed: false
    grid: {swimmer.a_over_lambda: [0.05, 0.1, 0.16, 0.22, 0.3, 0.4]}
  - name: beds
    scene: ../bed_paper_fast.yaml  # docs/physics.md, 'A fast bed'
  - name: swims
    scene: ../swim_uniform.yaml
    inputs: {bed.file: beds/bed.h5}
    grid: {swimmer.a_over_lambda: [0.05, 0.1, 0.16, 0.22, 0.3, 0.4]}
