# expect: {file}:3:1: materail: unknown key; did you mean 'material'? (valid keys: kind, name, seed, threads, time, material, gravity, container, grains, pour, swimmer, rft, drag, bed, output)
kind: grains
materail:
  k: 2e6
grains:
  positions: [[0.01, 0.01, 0.01]]
