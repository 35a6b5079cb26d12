# expect: 1 | overlap
kind: grains
time: {duration: 0.01}
container: {size: [0.02, 0.02, 0.02]}
gravity: [0, 0, 0]
grains: {positions: [[0.01, 0.01, 0.01]], velocities: [[99, 0, 0]]}
