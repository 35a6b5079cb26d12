# Run rft/body=tapered,model=3dof,a_over_lambda=0.4 of study 'paper' (/work/main/scenes/studies/paper.yaml), written by sandfish study.
# Run it alone with: sandfish run {study}/rft/body=tapered,model=3dof,a_over_lambda=0.4/scene.yaml
kind: rft
swimmer:
  body: tapered
  a_over_lambda: 0.4
  frequency: 4.0
rft:
  model: 3dof
  depth: 0.047
name: paper/rft/body=tapered,model=3dof,a_over_lambda=0.4
output:
  dir: {study}/rft/body=tapered,model=3dof,a_over_lambda=0.4
