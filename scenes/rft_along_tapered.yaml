# RFT forces along the paper-scale tapered swim's own kinematics (run
# scenes/swim_tapered.yaml first), segment by segment beside the DEM forces
# (paper Figs. 6-7): the laws of Table 2 at the body's depth (4.7 cm).
kind: rft
swimmer:
  body: tapered
rft:
  kinematics: ../runs/swim_tapered/run.h5
