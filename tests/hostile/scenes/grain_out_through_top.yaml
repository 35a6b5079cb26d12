# expect: 1 | left the container through the open top
kind: grains
time: {duration: 0.1}
container: {size: [0.02, 0.02, 0.02]}
grains: {positions: [[0.01, 0.01, 0.0015]], velocities: [[0, 0, 99]]}
