# Resistive force theory sweeps (scripts/rft_sweep.py runs this and draws
# them): speed and wave efficiency against A/lambda at 4 Hz for both bodies
# and both models (forward thrust-drag balance, 3-DOF), and speed against
# frequency at A/lambda = 0.22 (3-DOF), and the wave efficiency against
# frequency with rate laws (stage rate). RFT has no randomness: one run per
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
  # The bed's rate laws (docs/rft.md, 'A rate law'): speed against f at
  # A/lambda = 0.22 with the rates our bed's rod drags measure on the long
  # faces (0.855 s/m, at 45 degrees) and on the end caps head-on (7.07 s/m),
  # and the rates the tapered and uniform swimmers' own head drags show from
  # 1 to 4 Hz (1.80 and 2.19 s/m, scripts/frequency_work.py --from 1), on
  # either, both or neither; the laws hold as given at 0.1 m/s.
  - name: rate
    scene: ../rft_uniform.yaml
    per_seed: false
    grid:
      swimmer.body: [uniform, tapered]
      rft.model: [forward, 3dof]
      swimmer.frequency: [0.5, 1, 2, 3, 4]
      rft.body_law.rate: [0, 0.855]
      rft.head_law.rate: [0, 1.80, 2.19, 7.07]
