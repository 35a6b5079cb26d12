# expect: {file}:3:7: seed: expected an integer, got '1.5'
kind: grains
seed: 1.5
grains:
  positions: [[0.01, 0.01, 0.01]]
