# The uniform sandfish undulating in vacuum (no medium, no in-plane gravity)
# for two cycles at the paper's gait (A/lambda = 0.22, f = 4 Hz). The motors
# are internal: the centre of mass stays put, the angular momentum stays
# zero, and the torques are purely inertial. Writes joint angles (actual and
# prescribed), torques, power and link poses to runs/vacuum_uniform/run.h5.
kind: vacuum
time:
  duration: 0.5
swimmer:
  body: uniform
  a_over_lambda: 0.22
  frequency: 4.0
  steps_per_cycle: 2500
output:
  observables_interval: 0.001
  thermo_interval: 0.05
