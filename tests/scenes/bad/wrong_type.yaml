# expect: {file}:4:6: material.k: expected a number in kg s^-2 m^-1/2, got 'stiff'
kind: grains
material:
  k: stiff
grains:
  positions: [[0.01, 0.01, 0.01]]
