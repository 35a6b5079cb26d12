# expect: 65 | time.duration: must be
kind: grains
time: {duration: 1e300}
container: {size: [0.02, 0.02, 0.02]}
grains: {positions: [[0.01, 0.01, 0.0015]]}
