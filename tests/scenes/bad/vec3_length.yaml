# expect: {file}:3:10: gravity: expected a list of three numbers [x, y, z], got a list of 2
kind: grains
gravity: [0, -9.81]
grains:
  positions: [[0.01, 0.01, 0.01]]
