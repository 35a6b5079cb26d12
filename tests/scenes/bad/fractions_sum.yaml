# expect: {file}:5:14: pour.fractions: fractions must sum to 1, they sum to 1.1
kind: bed
pour:
  diameters: [3.0e-3, 3.4e-3]
  fractions: [0.5, 0.6]
