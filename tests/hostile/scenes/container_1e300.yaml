# expect: 65 | container.size[0]: must be
kind: grains
time: {duration: 0.01}
container: {size: [1e300, 0.02, 0.02]}
grains: {positions: [[0.01, 0.01, 0.0015]]}
