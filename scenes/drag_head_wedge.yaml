# The tapered body's head as a rod (assets/rod_wedge_2cm.obj: the last sixth
# of the tapered body, 2 cm long, 1.6 -> 0.2 cm wide, 1.6 cm high) pushed
# narrow end first along its axis at 0.1 m/s, its axis at the swim's depth
# (3.9 cm), for 2 cm. Beside it drag_head_blunt.yaml, the blunt block of the
# same size: their drags' ratio is the tapered head's saving without the
# swim (Fig. 9: the paper's 18 %; scenes/studies/head_taper.yaml runs both).
base: drag_rod.yaml
drag:
  mesh: ../assets/rod_wedge_2cm.obj
  angle_deg: 0
  depth: 0.039
output:
  dir: runs/drag_head_wedge
