# expect: 65 | gravity[2]: must be
kind: grains
time: {duration: 0.01}
container: {size: [0.02, 0.02, 0.02]}
gravity: [0, 0, -1e20]
grains: {positions: [[0.01, 0.01, 0.0015]]}
