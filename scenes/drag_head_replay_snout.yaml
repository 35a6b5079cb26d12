# The uniform body's snout as a short rod: a 1.6 x 1.6 x 0.4 cm block (its
# last two segments) replaying those two segments of a uniform swim, so that
# its cap turns with the snout as the swimming head's does. Beside the 2 cm
# block of drag_head_replay_blunt.yaml, which follows the chord of the last
# ten segments, it tests whether the rigid head's orientation is what raises
# its cap's drag above the swimming head's (docs/drag.md, 'Replaying a swim').
base: drag_head_replay_blunt.yaml
drag:
  mesh: ../assets/rod_square_4mm.obj
  kinematics: ../runs/swim_uniform/run.h5
  first_link: -2
output:
  dir: runs/drag_head_replay_snout
