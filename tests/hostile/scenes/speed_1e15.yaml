# expect: 65 | grains.velocities[0][0]: must be
kind: grains
time: {duration: 0.01}
container: {size: [0.02, 0.02, 0.02]}
grains: {positions: [[0.01, 0.01, 0.0015]], velocities: [[1e15, 0, 0]]}
