# The causes we see for rows of docs/paper.md outside the paper's value,
# keyed by the row's id (scripts/paper_report.py prints a row's cause only
# while the row is outside). What we think, and the run that would test it;
# docs/swimming.md has the single-bed discussion these come from.
p2p_U22: >-
  The forward speed swings between about 0.06 and 0.32 m/s in one bed
  (docs/swimming.md, Fig. 4), twice the paper's relative swing, at the
  paper's 2 f. Two candidates: the head drag, which the speed follows in
  antiphase, swings harder in our bed (interior 0.628; the paper's 0.60 is
  most likely the container's fill, which ours matches); and the paper's
  curve may be smoothed (an average, or its sampling) where ours is a
  Fourier series to 10 f of one bed. Test: the study's swims_dense, the
  same swim in denser beds (interior 0.636), rows dense_* under Fig. 4: if
  the oscillation grows with phi, a looser bed would swing less, but the
  paper's law holds none looser than 0.628 (docs/physics.md).
p2p_T22: >-
  As for the uniform body (p2p_U22).
speed_taper: >-
  The tapered head drags 31 % less, but the thin tail third (0.2 to 1.6 cm)
  thrusts less by about as much (docs/swimming.md); the paper's Working
  Model 2D body has stepped cuboid segments where ours are slices of the
  mesh with inclined side faces (docs/swimmer.md).
power_taper: >-
  The lower head drag and the thin tail both cut the tapered body's power
  more than in the paper (docs/swimming.md); the same cause as speed_taper.
slope_tapered: >-
  The 4 Hz point alone puts the tapered work per cycle 21 % below the
  paper's 0.32 J in one bed (docs/swimming.md); the cause is that of
  power_taper.
head_share_T22: >-
  For the tapered body the "head" is the last sixth of the segments
  (DESIGN.md), which also does lateral work; the paper's tapered head is
  the tapered segments at the snout.
rod_broadside_natural: >-
  2.5 % above the paper's 4.95 N, just outside. Table 2 holds the paper's
  fitted laws, not its raw data, so a few per cent around them is as close
  as the comparison reads. The friction regularisation moves both face
  forces up (slip_kappa 1: broadside faces +4 %, axial faces +23 %;
  docs/physics.md, 'Friction regularisation'), so no kappa matches both
  faces; kappa = 0.1 stays the default.
rod_axial_faces_natural: >-
  11 % below the paper's 0.56 N, just outside; see rod_broadside_natural
  (slip_kappa 1 would put it about 10 % above instead).
rod_broadside_dense: >-
  See rod_broadside_natural; the denser bed is not the paper's packing.
rod_axial_faces_dense: >-
  See rod_axial_faces_natural; the denser bed is not the paper's packing.
opt_rft_3dof: >-
  The 3-DOF model lets the body recoil and yaw (14 degrees at A/lambda 0.22
  against the DEM's about 9), which costs more speed at small amplitudes
  and moves the optimum to about 0.24 (0.25 on docs/rft.md's grid). The
  paper's RFT is the forward-only balance (its introduction: "only motion
  in the forward direction was considered"), row opt_rft_forward.
opt_rft_forward: >-
  The top of a flat maximum: the forward balance's speed is within 0.7 %
  from A/lambda 0.20 to 0.25 (docs/rft.md), and its vertex, 0.222, is a
  hair above "about 0.2" read as 0.18-0.22; the paper's own typical animal
  is A/lambda = 0.22.
