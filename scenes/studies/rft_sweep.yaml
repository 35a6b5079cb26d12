# Resistive force theory sweeps (scripts/rft_sweep.py runs this and draws
# them): speed and wave efficiency against A/lambda at 4 Hz for both bodies
# and both models (forward thrust-drag balance, 3-DOF), and speed against
# frequency at A/lambda = 0.22 (3-DOF). RFT has no randomness: one run per
# point. Under a minute on 2 cores.
name: rft_sweep
stages:
  - name: amplitude
    scene: ../rft_uniform.yaml
    per_seed: false
    grid:
      swimmer.body: [uniform, tapered]
      rft.model: [forward, 3dof]
      swimmer.a_over_lambda: [0.05, 0.1, 0.15, 0.2, 0.22, 0.25, 0.3, 0.35, 0.4, 0.5]
  - name: frequency
    scene: ../rft_uniform.yaml
    per_seed: false
    grid:
      swimmer.body: [uniform, tapered]
      swimmer.frequency: [0.5, 1, 2, 4, 8, 16]
