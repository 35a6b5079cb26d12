# expect: {file}:4:12: material.density: must be > 0, got -2470
kind: grains
material:
  density: -2470
grains:
  positions: [[0.01, 0.01, 0.01]]
