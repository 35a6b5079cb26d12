# expect: {file}:5:15: grains.velocities: expected 2 entries (one per grain) or none, got 1
kind: grains
grains:
  positions: [[0.01, 0.01, 0.01], [0.02, 0.01, 0.01]]
  velocities: [[0, 0, 1]]
