# Run rft/body=tapered,model=forward,a_over_lambda=0.2 of study 'paper' (/work/main/scenes/studies/paper.yaml), written by sandfish study.
# Run it alone with: sandfish run {study}/rft/body=tapered,model=forward,a_over_lambda=0.2/scene.yaml
kind: rft
swimmer:
  body: tapered
  a_over_lambda: 0.2
  frequency: 4.0
rft:
  model: forward
  depth: 0.047
name: paper/rft/body=tapered,model=forward,a_over_lambda=0.2
output:
  dir: {study}/rft/body=tapered,model=forward,a_over_lambda=0.2
