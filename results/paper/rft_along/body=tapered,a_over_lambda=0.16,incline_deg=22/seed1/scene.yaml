# Run rft_along/body=tapered,a_over_lambda=0.16,incline_deg=22/seed1 of study 'paper' (/work/main/scenes/studies/paper.yaml), written by sandfish study.
# Run it alone with: sandfish run {study}/rft_along/body=tapered,a_over_lambda=0.16,incline_deg=22/seed1/scene.yaml
kind: rft
swimmer:
  body: tapered
  a_over_lambda: 0.16
  incline_deg: 22
rft:
  kinematics: {study}/swims/body=tapered,a_over_lambda=0.16,incline_deg=22,depth=0.01,duration=0.56/seed1/run.h5
seed: 1
name: paper/rft_along/body=tapered,a_over_lambda=0.16,incline_deg=22/seed1
output:
  dir: {study}/rft_along/body=tapered,a_over_lambda=0.16,incline_deg=22/seed1
