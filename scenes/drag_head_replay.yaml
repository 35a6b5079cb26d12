# The tapered head as a rod that replays a swim's head: the 2 cm wedge of
# drag_head_wedge.yaml (the last sixth of the tapered body) follows the
# recorded motion of a swim's last ten segments (their mean position, the
# chord's heading; docs/drag.md, 'Replaying a swim'), in the same bed as the
# swim, from the swim's actuation start for its first two cycles; the drag
# against the axis is averaged over the second (the same stretch of the
# swim's time as its summary's source_head_drag_n). Run scenes/swim_tapered.yaml
# first; scenes/studies/head_replay.yaml runs it against both bodies' heads
# and the blunt block (drag_head_replay_blunt.yaml).
base: drag_head_wedge.yaml
time:
  duration: 0.52
bed:
  file: ../runs/bed_paper/bed.h5
drag:
  motion: replay
  kinematics: ../runs/swim_tapered/run.h5
  first_link: -10
  last_link: -1
  start_time: 0.02
  average_from: 0.5
  active_margin: 0.02
output:
  dir: runs/drag_head_replay
