# expect: 65 | container.size: side x is 0.001 m, narrower than the largest grain
kind: grains
time: {duration: 0.01}
container: {size: [0.001, 0.02, 0.02]}
grains: {positions: [[0.0005, 0.01, 0.0015]]}
