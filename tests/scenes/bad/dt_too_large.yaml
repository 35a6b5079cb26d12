# expect: {file}:4:7: time.dt: dt = 0.0001 s resolves the shortest contact (0.000121 s: two 3 mm grains at 1 m/s, k = 2e+06) with only 1.2 steps, fewer than min_steps_per_contact = 10; use dt <= 1.21e-05 s, or dt: auto (2.43e-06 s)
kind: grains
time:
  dt: 1e-4
grains:
  positions: [[0.01, 0.01, 0.01]]
