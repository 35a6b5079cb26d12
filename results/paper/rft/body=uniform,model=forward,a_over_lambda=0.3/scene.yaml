# Run rft/body=uniform,model=forward,a_over_lambda=0.3 of study 'paper' (/work/main/scenes/studies/paper.yaml), written by sandfish study.
# Run it alone with: sandfish run {study}/rft/body=uniform,model=forward,a_over_lambda=0.3/scene.yaml
kind: rft
swimmer:
  body: uniform
  a_over_lambda: 0.3
  frequency: 4.0
rft:
  model: forward
  depth: 0.047
name: paper/rft/body=uniform,model=forward,a_over_lambda=0.3
output:
  dir: {study}/rft/body=uniform,model=forward,a_over_lambda=0.3
