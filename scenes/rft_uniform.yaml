# Resistive force theory for the uniform sandfish at the paper's gait
# (A/lambda = 0.22, f = 4 Hz, 4.7 cm deep): forward force, lateral force and
# torque balanced at every instant for three cycles. Runs in well under a
# second; scripts/rft_sweep.py sweeps A/lambda and f.
kind: rft
swimmer:
  body: uniform
  a_over_lambda: 0.22
  frequency: 4.0
rft:
  model: 3dof
  depth: 0.047
