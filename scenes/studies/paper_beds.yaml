# The four paper beds (seeds 1-4) the paper averages over, by one command,
# at two packings: the natural pour at the paper's container fill 0.60
# (interior 0.628; what every paper scene uses), and a denser 0.636 reached
# by annealing (the paper law holds no bed looser than its natural pour:
# docs/physics.md, 'Preparing a bed at a chosen packing'). In every bed the
# paper's square rod (4 cm, axis 7.6 cm deep, 0.1 m/s) is dragged broadside
# and along its axis (Table 2's two extremes). Swims and the other
# experiments take their beds from beds_natural/<seed>/bed.h5. About 2.5
# hours on 2 cores (eight beds of ~9 min, sixteen drags of 3-5 min); plan it
# with --dry-run, run it in pieces (it resumes), or submit it to Slurm.
#   build/sandfish study scenes/studies/paper_beds.yaml
name: paper_beds
seeds: [1, 2, 3, 4]
threads: 2
stages:
  - name: beds_natural
    scene: ../bed_paper_fast.yaml
  - name: drags_natural
    scene: ../drag_rod.yaml
    inputs: {bed.file: beds_natural/bed.h5}
    grid: {drag.angle_deg: [90, 0]}
  - name: beds_dense
    scene: ../bed_paper_fast.yaml
    set: {pour.target_volume_fraction: 0.636}
  - name: drags_dense
    scene: ../drag_rod.yaml
    inputs: {bed.file: beds_dense/bed.h5}
    grid: {drag.angle_deg: [90, 0]}
