# Run rft/body=uniform,model=3dof,a_over_lambda=0.1 of study 'paper' (/work/main/scenes/studies/paper.yaml), written by sandfish study.
# Run it alone with: sandfish run {study}/rft/body=uniform,model=3dof,a_over_lambda=0.1/scene.yaml
kind: rft
swimmer:
  body: uniform
  a_over_lambda: 0.1
  frequency: 4.0
rft:
  model: 3dof
  depth: 0.047
name: paper/rft/body=uniform,model=3dof,a_over_lambda=0.1
output:
  dir: {study}/rft/body=uniform,model=3dof,a_over_lambda=0.1
