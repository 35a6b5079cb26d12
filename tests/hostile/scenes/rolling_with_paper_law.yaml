# expect: 65 | material.rolling_friction: rolling resistance is part of the hertz_mindlin law
kind: grains
time: {duration: 0.01}
container: {size: [0.02, 0.02, 0.02]}
material: {rolling_friction: 0.2}
grains: {positions: [[0.01, 0.01, 0.0015]]}
