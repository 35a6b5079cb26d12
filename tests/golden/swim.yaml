# The golden regression swim: a half-size uniform body (6 cm, scale 0.0005)
# 5 mm under the surface of tests/golden/bed.yaml's bed, 8 Hz, one cycle
# after 0.02 s of held settling, multibody coupled every DEM step. The bed
# file is given on the command line (--set bed.file=...).
kind: swim
time: {duration: 0.145, impact_speed: 0.5, steps_per_contact: 25}
swimmer:
  body: uniform
  scale: 0.0005
  mass: 0.00175
  frequency: 8
  position: [0.035, 0.025, 0]
  depth: 0.005
  actuation_start: 0.02
  coupling_substeps: 1
output: {observables_interval: 0.01, thermo_interval: 0.1}
