# expect: 65 | grains.positions: grains 0 and 1 overlap by 100.0% | one position
kind: grains
time: {duration: 0.01}
container: {size: [0.02, 0.02, 0.02]}
grains: {positions: [[0.01, 0.01, 0.0015], [0.01, 0.01, 0.0015]]}
