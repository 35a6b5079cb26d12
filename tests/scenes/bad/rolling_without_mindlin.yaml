# expect: {file}:4:21: material.rolling_friction: rolling resistance is part of the hertz_mindlin law; set material.contact_law: hertz_mindlin, or rolling_friction: 0
kind: grains
material:
  rolling_friction: 0.1
grains:
  positions: [[0.01, 0.01, 0.01]]
