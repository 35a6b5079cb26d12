base: base_parent.yaml
seed: 9
time:
  duration: 0.02
