# The blunt block of drag_head_blunt.yaml replaying a swim's head, as
# drag_head_replay.yaml does with the wedge.
base: drag_head_replay.yaml
drag:
  mesh: ../assets/rod_square_2cm.obj
output:
  dir: runs/drag_head_replay_blunt
