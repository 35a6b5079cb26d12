# A few grains falling under gravity onto the floor of a small box and
# bouncing to rest. The smallest complete scene: writes run.h5 (H5MD),
# run.xmf (ParaView), summary.json and log.txt.
kind: grains
time:
  duration: 0.3
container:
  size: [0.02, 0.02, 0.02]
grains:
  diameter: [3.0e-3, 3.4e-3, 3.0e-3, 3.4e-3]
  positions:
    - [0.005, 0.005, 0.010]
    - [0.015, 0.005, 0.015]
    - [0.005, 0.015, 0.020]
    - [0.0101, 0.0099, 0.004]
output:
  thermo_interval: 0.03
  snapshot_interval: 0.01
