# The README's default scene (scripts/demo.sh runs scenes/bed_swim_small.yaml
# first): the uniform sandfish (12 cm, 14 g) swimming one cycle at 4 Hz,
# A/lambda = 0.22, top 1.5 cm under the surface of an 18 x 7 x 5 cm bed of the
# paper's grains (21,800), after 0.05 s held. Multibody every 10 DEM steps.
# Prints the swimming summary; scripts/plot_swim.py runs/default draws it.
base: swim_uniform_small.yaml
time:
  duration: 0.30
swimmer:
  actuation_start: 0.05
output:
  dir: runs/default
  snapshot_interval: 0.025
