# expect: 65 | material.G_n: must be
kind: grains
time: {duration: 0.01}
container: {size: [0.02, 0.02, 0.02]}
material: {G_n: 1e20}
grains: {positions: [[0.01, 0.01, 0.0015]]}
