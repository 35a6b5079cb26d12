# A cause test for docs/paper.md, Fig. 9 (rows head_taper, speed_taper): in
# the swims the tapered head drags 32 % less than the blunt one, where the
# heads pushed straight ahead as rods differ by 17-22 % (head_taper.yaml), and
# the tapered head drags 15 % less than its wedge pushed straight. The
# candidate: the tapered head's larger sideways swing. Here each head shape
# (the wedge and the blunt block, 2 cm) replays the recorded motion of each
# swim's head (its last ten segments, the swim's first two cycles; drag
# averaged over the second) in the swim's own bed. If the swing is the cause,
# the wedge drags less on the tapered head's path than on the uniform's, and
# about what the tapered head drags in its swim. The swims and beds are the
# paper study's; take them:
#   build/sandfish study scenes/studies/head_replay.yaml --take-from runs/studies/paper
# About 3.5 min a replay on 2 cores (5 per bed, and the held snout in bed 1).
name: head_replay
seeds: [1, 2]
threads: 2
stages:
  - name: beds
    scene: ../bed_paper_fast.yaml
  - name: swims
    scene: ../swim_uniform.yaml
    inputs: {bed.file: beds/bed.h5}
    zip:
      swimmer.body: [uniform, tapered]
      swimmer.a_over_lambda: [0.22, 0.22]
      swimmer.incline_deg: [0, 0]
  # match.swimmer.body picks the swim whose head is replayed (docs/studies.md).
  - name: wedge
    scene: ../drag_head_replay.yaml
    inputs: {bed.file: beds/bed.h5, drag.kinematics: swims/run.h5}
    grid: {match.swimmer.body: [uniform, tapered]}
  - name: blunt
    scene: ../drag_head_replay_blunt.yaml
    inputs: {bed.file: beds/bed.h5, drag.kinematics: swims/run.h5}
    grid: {match.swimmer.body: [uniform, tapered]}
  # The uniform snout alone (its last two segments as a 4 mm block): does
  # the cap's orientation, the snout's rather than a 2 cm chord's, account
  # for the rigid block's higher cap drag?
  - name: snout
    scene: ../drag_head_replay_snout.yaml
    inputs: {bed.file: beds/bed.h5, drag.kinematics: swims/run.h5}
    grid: {match.swimmer.body: [uniform]}
  # The same snout held 0.3 s before it moves, as the swims' bodies are (the
  # replays above are held 0.02 s): does the bed's settling around the head
  # account for the rest of the rigid head's higher drag?
  - name: snout_held
    scene: ../drag_head_replay_snout.yaml
    inputs: {bed.file: beds/bed.h5, drag.kinematics: swims/run.h5}
    seeds: [1]
    set: {drag.start_time: 0.3, time.duration: 0.8}
    grid: {match.swimmer.body: [uniform]}
compare:
  - {stage: wedge, key: match.swimmer.body, a: tapered, b: uniform, paired: true}
  - {stage: blunt, key: match.swimmer.body, a: tapered, b: uniform, paired: true}
