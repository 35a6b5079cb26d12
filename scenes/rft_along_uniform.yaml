# RFT forces along the paper-scale uniform swim's own kinematics (run
# scenes/swim_uniform.yaml first), segment by segment beside the DEM forces
# (paper Figs. 6-7): the laws of Table 2 at the body's depth (4.7 cm).
kind: rft
swimmer:
  body: uniform
rft:
  kinematics: ../runs/swim_uniform/run.h5
