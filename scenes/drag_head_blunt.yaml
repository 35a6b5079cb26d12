# The blunt head's block (assets/rod_square_2cm.obj: 1.6 x 1.6 x 2 cm) pushed
# flat face first along its axis, as drag_head_wedge.yaml pushes the tapered
# head: the same depth (3.9 cm), speed (0.1 m/s) and distance (2 cm).
base: drag_head_wedge.yaml
drag:
  mesh: ../assets/rod_square_2cm.obj
output:
  dir: runs/drag_head_blunt
