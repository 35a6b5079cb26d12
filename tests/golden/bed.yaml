# The golden regression bed (tests/run/test_swim.cpp, scripts/golden_swim.py):
# 14 x 5 x 3.5 cm of 4.0/4.5 mm grains (about 4,000), coarse so the test runs
# in seconds.
kind: bed
time: {impact_speed: 0.5, steps_per_contact: 25}
container: {size: [0.14, 0.05, 0.035]}
pour: {diameters: [4.0e-3, 4.5e-3], settle_speed: 0.05, relax_time: 0.005}
output: {thermo_interval: 0.1}
