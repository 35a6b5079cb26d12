# expect: 65 | material.k: must be
kind: grains
time: {duration: 0.01}
container: {size: [0.02, 0.02, 0.02]}
material: {k: 1e-300}
grains: {positions: [[0.01, 0.01, 0.0015]]}
