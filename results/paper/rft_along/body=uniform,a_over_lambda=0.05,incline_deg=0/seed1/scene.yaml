# Run rft_along/body=uniform,a_over_lambda=0.05,incline_deg=0/seed1 of study 'paper' (/work/main/scenes/studies/paper.yaml), written by sandfish study.
# Run it alone with: sandfish run {study}/rft_along/body=uniform,a_over_lambda=0.05,incline_deg=0/seed1/scene.yaml
kind: rft
swimmer:
  body: uniform
  a_over_lambda: 0.05
  incline_deg: 0
rft:
  kinematics: {study}/swims/body=uniform,a_over_lambda=0.05,incline_deg=0,depth=0.039,duration=1.05/seed1/run.h5
seed: 1
name: paper/rft_along/body=uniform,a_over_lambda=0.05,incline_deg=0/seed1
output:
  dir: {study}/rft_along/body=uniform,a_over_lambda=0.05,incline_deg=0/seed1
