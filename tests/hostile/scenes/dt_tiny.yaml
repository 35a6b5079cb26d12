# expect: 65 | time.dt
kind: grains
time: {duration: 0.01, dt: 1e-300}
container: {size: [0.02, 0.02, 0.02]}
grains: {positions: [[0.01, 0.01, 0.0015]]}
