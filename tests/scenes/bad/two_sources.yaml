# expect: {file}:2:7: kind: a 'grains' scene needs exactly one grain source: a 'grains', 'pour' or 'bed' section (this scene has 2)
kind: grains
grains:
  positions: [[0.01, 0.01, 0.01]]
pour:
  count: 10
