# expect: {file}:2:7: kind: expected one of: grains, bed, vacuum, rft, swim, drag; got 'grain' (did you mean 'grains'?)
kind: grain
grains:
  positions: [[0.01, 0.01, 0.01]]
