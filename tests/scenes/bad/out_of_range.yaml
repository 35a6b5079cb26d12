# expect: {file}:4:12: material.density: must be >= 1 and <= 30000, got -2470 (solids lie between foams and osmium, 22,600 kg/m^3)
kind: grains
material:
  density: -2470
grains:
  positions: [[0.01, 0.01, 0.01]]
