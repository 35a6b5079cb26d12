# expect: 65 | time.
kind: grains
time: {duration: 0.01, impact_speed: 1e-300}
container: {size: [0.02, 0.02, 0.02]}
grains: {positions: [[0.01, 0.01, 0.0015]]}
