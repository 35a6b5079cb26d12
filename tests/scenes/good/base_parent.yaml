kind: grains
seed: 7
time:
  duration: 0.01
  impact_speed: 0.5
container:
  size: [0.02, 0.02, 0.02]
grains:
  positions: [[0.01, 0.01, 0.005]]
