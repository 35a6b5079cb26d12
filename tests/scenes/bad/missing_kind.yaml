# expect: {file}:2:1: kind: required key is missing (expected one of: grains, bed, vacuum, rft, swim, drag)
grains:
  positions: [[0.01, 0.01, 0.01]]
