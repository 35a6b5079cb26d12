# The causes we see for rows of docs/paper.md outside the paper's value,
# keyed by the row's id (scripts/paper_report.py prints a row's cause only
# while the row is outside). What we think, and the run that would test it;
# docs/swimming.md has the single-bed discussion these come from.
p2p_U22: >-
  Not found; the two candidates we named are ruled out. The forward speed
  swings between about 0.06 and 0.32 m/s (docs/swimming.md, Fig. 4), at the
  paper's 2 f, about twice the paper's relative swing. (1) Smoothing: the
  swing is the 2 f harmonic itself, not grain noise a smoother curve would
  lose. Bed by bed, twice the 2 f harmonic's amplitude alone is 1.20-1.27
  of the mean speed (tapered 1.19-1.23), the Fourier series to 2 f gives
  1.22-1.31, and the mean curve of the four beds, the average the paper
  took of its forces, still swings 1.29 (tapered 1.26)
  (scripts/speed_oscillation.py). (2) Packing: the same swim in the four
  denser beds (interior 0.636 against 0.628, rows dense_*) drags 5 % more
  at the head and swims 3 % slower, but its oscillation does not change
  (+2 % ± 5 %; the four-bed mean curve 1.30). So a bed of another packing,
  as the paper's might be, would not halve it. The gait itself in a smooth,
  rate-independent medium without inertia, RFT's 3dof swim with the paper's
  laws (stage rft), swings 0.93 for the uniform body and 1.51 for the
  tapered one, where the two differ only in their mass distribution
  (docs/rft.md). So the gait's own recoil exceeds 0.6 there too, though
  RFT's recoil is not the DEM's (it yaws 14 degrees against 7.1 and 9.7).
  Left untested: the paper's body (RFT's 0.93 against 1.51 shows how much
  the mass distribution, which sets where the CoM sits, can matter) and
  how the paper read its 60 % (one curve, Fig. 4A).
p2p_T22: >-
  As for the uniform body (p2p_U22).
speed_taper: >-
  The mechanism the paper names is there, and larger: the tapered head
  drags 32 % less than the blunt one (row head_taper: the shapes' saving on
  a swimming path, 28-31 % for rigid heads replaying either swim's head).
  But the tapered body's thrust is lower by as much (over a cycle thrust
  balances drag: 0.96 against 1.41 N), and the thin tail third (0.2 to
  1.6 cm wide) is where it is lost (docs/swimming.md), so the speed gains
  only 3 %. The outline is the paper's (its widths and height,
  docs/swimmer.md; its Fig. 9 text: the tapered part's surface is not
  parallel to the axis, as ours is not). The tapered body's larger lateral
  swing (row lat_taper, +180 %) does not relieve its head (a wedge drags
  the same on either body's head path, docs/drag.md); whether it costs the
  thin tail thrust is untested. The paper describes the tail (near-zero
  force where a segment moves along its axis) but gives no number to
  compare.
power_taper: >-
  The lower head drag and the thin tail both cut the tapered body's power
  more than in the paper (docs/swimming.md); the same cause as speed_taper.
cot_f_uniform: >-
  The work per cycle grows with f and the stride shrinks (bed 1,
  scripts/frequency_work.py --rate 0.855). At 0.5, 1, 2, 3 and 4 Hz the
  work per cycle is 0.266, 0.288, 0.317, 0.337 and 0.357 J, +35 % from 0.5
  to 4 Hz, and the distance per cycle 55.7, 54.0, 52.7, 51.0 and 49.9 mm,
  -10.4 % (the wave efficiency falls from 0.638 to 0.572), so the cost of
  transport rises 50 %, from 34.7 to 52.2. The work is mostly the bed's
  rate law. Drag measured at constant speed grows as 1 + c v, with
  c = 0.855 s/m at 45 degrees and 1.39 s/m broadside (docs/drag.md,
  'Speed'). Weighting the medium's power, segment by segment and sample by
  sample, by 1 + c |v| gives the factor by which such a law raises the work
  above its rate-independent part. With c = 0.855 that factor grows 26.8 %
  from 0.5 to 4 Hz, and the work per cycle divided by it is 0.255, 0.266,
  0.272, 0.271 and 0.270 J: constant to 2.2 % from 1 to 4 Hz, with the
  0.5 Hz point 4.2 % below; the broadside slope over-corrects (-5.3 % from
  0.5 to 4 Hz). The segments sweep the bed at power-weighted RMS speeds of
  0.052 m/s at 0.5 Hz to 0.40 m/s at 4 Hz, where the law adds 4 to 32 %.
  Below 0.05 m/s the bed's law is steeper than its linear fit (the long
  faces' axial drag rises 14 % from 0.025 to 0.05 m/s and 4 % from 0.05 to
  0.1, docs/drag.md, 'Speed'), which would lower the 0.5 Hz work further
  than the fit does; that is our reading of the 4 %, not a test. The
  paper's statement holds for a rate-independent medium, which its RFT is
  and our bed is not (row rise_freq: the 4 Hz rod feels 1.37 times the 1 Hz
  rod's force mid-stroke). The shrinking stride is the head's rate law.
  The head drag grows 39.5 % from 0.5 to 4 Hz (1.01 to 1.41 N) while the
  forward speed grows 7.2 times, as 1 + c v with c = 2.46 s/m (2.19 s/m
  from 1 to 4 Hz, scripts/frequency_work.py --from 1). RFT with rate laws
  (docs/rft.md, 'A rate law'; scripts/rft_sweep.py) shows the sign comes
  from the head: a rate on the long faces alone (0.855 s/m) raises the
  efficiency from 1 to 4 Hz (+5.0 % forward, +13.2 % 3dof); adding a head
  rate of 2.19 s/m makes it fall 5.6 % (forward) and 3.0 % (3dof), against
  the DEM's 7.7 % (from 0.5 Hz: 6.8 % and 3.7 % against 10.4 %); with the
  rod caps' head-on 7.07 s/m it falls 16-18 %. Why the swimming head's
  drag is less rate-dependent than the rod's cap is not explained, and
  RFT with the swim's own head rate gives 39-73 % of the stride's fall
  (3.0 and 5.6 of 7.7 %).
slope_tapered: >-
  The fit through the origin over 0.5, 1, 2, 3 and 4 Hz (bed 1) gives
  0.246 +- 0.019 J, 23 % below the paper's 0.32 J; the work per cycle is
  0.189, 0.207, 0.226, 0.242 and 0.256 J. The tapered body does less work per
  cycle than the uniform one (0.256 against 0.357 J at 4 Hz), for the
  cause of power_taper: its lower head drag and its thin tail. The paper's
  slopes are in the ratio 0.82 (0.32 / 0.39), ours 0.72 (0.246 / 0.343).
cot_f_tapered: >-
  As for the uniform body (cot_f_uniform), the bed's rate law. From 0.5 to
  4 Hz the work per cycle grows 35.2 % (0.189, 0.207, 0.226, 0.242,
  0.256 J); divided by the rate law's factor with c = 0.855 s/m it is
  0.182, 0.191, 0.194, 0.194 and 0.193 J, constant to 1.5 % from 1 to
  4 Hz, with the 0.5 Hz point 4.8 % below (scripts/frequency_work.py
  --rate 0.855). The stride falls 6.0 % (54.2, 53.7, 51.4, 50.9 and
  50.9 mm), most of it between 1 and 2 Hz, against the uniform body's
  10.4 %, so the cost of transport rises 43.8 %, from 25.5 to 36.6. The
  head drag grows 35.0 % from 0.5 to 4 Hz (0.71 to 0.96 N) against the
  blunt head's 39.5 %, as 1 + c v with c = 2.09 s/m (1.80 s/m from 1 to
  4 Hz); as for the uniform body the stride's fall is the head's rate law:
  RFT with the long faces' 0.855 s/m and a head rate of 1.80 s/m gives
  -4.1 % (forward) and -1.0 % (3dof) from 1 to 4 Hz against the DEM's
  -5.3 %. The RFT bodies differ by 0.1 points at most; RFT tells the two
  bodies apart only through the head rate each swim shows.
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
  against the uniform DEM body's 7.1), which costs more speed at small amplitudes
  and moves the optimum to about 0.24 (0.25 on docs/rft.md's grid). The
  paper's RFT is the forward-only balance (its introduction: "only motion
  in the forward direction was considered"), row opt_rft_forward.
opt_rft_forward: >-
  The top of a flat maximum: the forward balance's speed is within 0.7 %
  from A/lambda 0.20 to 0.25 (docs/rft.md), and its vertex, 0.222, is a
  hair above "about 0.2" read as 0.18-0.22; the paper's own typical animal
  is A/lambda = 0.22.
eta_U22: >-
  The paper's number is the animal's (about 0.5); of its simulation it says
  only that it "agreed well", and Fig. 3B draws the simulation as a bar
  from the uniform to the tapered body that the text gives no value for. Our
  uniform body is 14 % above 0.5. The relation the paper does state holds:
  the forward RFT is 21 % above our DEM (row eta_rft_forward_U22), as the
  paper's is about 20 % above its simulation, so our DEM and our RFT (Table
  2's laws, docs/rft.md: eta 0.690) are high together. Candidates, untested:
  the paper's simulated bar sits above 0.5 too (the figure cannot be read
  here), or the bed: the paper's RFT constants are its own rod drags, and
  ours are 2-5 % above Table 2 in the natural beds (Table 2 rows).
eta_rft_3dof_U22: >-
  The paper's RFT is the forward-only balance ("only motion in the forward
  direction was considered"); that row (eta_rft_forward_U22) is within.
  The 3-DOF model lets the body recoil and yaw (14 degrees at A/lambda
  0.22, the DEM about 7 here), which costs 23 % of the speed (docs/rft.md),
  so it falls below the DEM; the paper makes no claim about it.
ymin0_U22: >-
  0.23 is two segments (1/60 of the body each) beyond 0.22, the edge of
  "near 0.2" read as 0.2 +- 10 %, and the same in every bed; the head-half
  minimum (0.88) sits on the edge of its band too. The paper reads both off
  Fig. 5D by eye. A minimum of y_RMS is where the yaw about the CoM cancels
  the wave (the paper's reading, and our corr_yaw_min < 0), so it moves
  with the CoM's position along the body and the yaw amplitude (about 7
  degrees here against the paper's 9); not tested.
rft_net_U22: >-
  Along the DEM's own kinematics the empirical relations' body thrust is
  the DEM's to 2 % (1.39-1.43 N against 1.40-1.43 N in beds 1-4): they do
  not overestimate thrust here, where the paper found they did; the net is
  negative because their head drag is 12-14 % above the DEM head's (1.59
  against 1.39-1.42 N, row rft_head_U22), which is about the whole deficit.
  The paper puts its thrust overestimate down to the slow rise of drag
  after a segment reverses (Fig. 8); in our bed that rise takes 0.17 of a
  half-cycle at 4 Hz (row rise_4hz), and the laws' thrust still matches.
rft_net_U05: >-
  At A/lambda = 0.05 the sign has another cause than at 0.22. Along the
  DEM's own kinematics the empirical relations give 34-44 % less body
  thrust than the DEM in the four beds (0.35-0.41 N against 0.62-0.64 N)
  and 3-12 % less head drag (0.56-0.60 against 0.62-0.64 N, row
  rft_head_U05, within): the net is negative because they underestimate
  the thrust, where at 0.22 they match it and overestimate the head's drag
  (row rft_net_U22). The paper's explanation of its overestimate, the slow
  rise of drag after a reversal (Fig. 8), would make steady laws
  overestimate the thrust more at a small amplitude, whose rise takes a
  larger fraction of the stroke (row rise_amp), not less; so it is not what
  sets the sign here. What makes the DEM body's thrust at 0.05 exceed the
  laws' is not tested: at this amplitude the segments move almost
  broadside to their axis and the thrust is a small difference of the
  body law's perpendicular and parallel parts.
rft_head_U22: >-
  Table 2's head law describes a rigid head, and along the swim's path it
  gives what a rigid head drags there. A 2 cm block replaying the uniform
  head's recorded path in beds 1 and 2 drags 1.61 N on its cap, and a 4 mm
  block following the snout's last two segments 1.52-1.54 N
  (scenes/studies/head_replay.yaml, docs/drag.md, 'The heads replayed'),
  against the law's 1.59 N along the same kinematics. The swimming head
  drags 1.41-1.42 N, 6-12 % below the rigid ones on its own path; holding
  the snout block 0.3 s before it moves, as the swims are held, changes
  its cap's drag by 0.5 %. The law itself agrees with our rods (the head law's
  C_S gamma 2.66 +- 0.09 N over four beds against Table 2's 2.73, row
  head_CSg). The
  swimming head's smaller drag is a property of the swim, not of the law.
  The candidate left: the head bends with the wave and the body follows it
  through the grains it has moved, where a rigid rod has the bed closing
  behind it. Not tested.
rft_over_dem_forward: >-
  The paper's two statements differ: its Fig. 3 text says the RFT
  overpredicts eta "by about 20 %", its speed comparison "about 25 %". At
  A/lambda = 0.22 ours is +21 %, within the first (row eta_rft_forward_U22)
  and 1.5 points below the second's band. At 0.05 (bed 1) the forward RFT
  is 21 % below the DEM, 0.0090 against 0.0115 m/s: both swims move about
  1 cm/s, and the difference is of two small numbers (the DEM's 0.05 swim
  over the four beds: 0.0115-0.0135 m/s). There the laws along the DEM's
  own kinematics give 34 % less body thrust than the DEM (0.41 against
  0.63 N; 34-44 % in the four beds) and 11 % less head drag (3-12 %; rows
  rft_net_U05, rft_head_U05).
  So at a small amplitude they underestimate the thrust, where the paper
  finds they overestimate it at 0.22 (our 0.22: equal to 2 %). With the
  amplitude stage (bed 1) the forward RFT against the DEM is -21, +19,
  +33, +21, +22 and +46 % at A/lambda 0.05, 0.1, 0.16, 0.22, 0.3 and 0.4
  (DEM 0.0115, 0.0757, 0.164, 0.199, 0.186, 0.136 m/s): a mean of +20 %
  over six, +28 % without 0.05, either side of the paper's 25 % read as
  22.5-27.5. The overestimate is not one number here: it is 19-33 % from
  0.1 to 0.3, the range of the paper's own comparison, and it grows at
  0.4, where the DEM body slows faster than the laws' (the DEM's optimum
  lies near 0.23, row opt_dem, the forward laws' at 0.222). One bed; the
  four beds' spread at 0.22 is 1.2 % of the speed.
opt_dem: >-
  Our DEM speed curve has a flat, skewed top: 0.164, 0.199 and 0.186 m/s
  at A/lambda 0.16, 0.22 and 0.30 (bed 1), so the parabola through those
  three puts the vertex right of 0.22, at 0.244. Part of that is the
  estimator on a coarse grid. On the same six amplitudes the RFT curves'
  vertex is 0.015 (forward: 0.237) and 0.012 (3-DOF: 0.249) above their
  optimum on the finer grid (0.222, 0.238). Cubic fits through four or
  five of our points give 0.238-0.240. Less that bias, the DEM swims
  fastest near 0.23, 5 % past the edge of "about 0.2" read as 0.18-0.22.
  One bed is not the cause: each speed perturbed by the four beds' spread
  at 0.22 (0.75 % standard deviation) keeps the vertex within 0.242-0.248
  (95 %). These numbers: scripts/amplitude_optimum.py.
  The paper's "about 0.2" is from its previous DEM study [21], whose grid
  it does not give. The test is DEM swims at 0.2 and 0.25 (bed 1, about
  40 minutes), which would remove the estimator's part.
rft_over_dem_3dof: >-
  As eta_rft_3dof_U22: the paper's RFT is the forward balance, +20 % above
  the DEM over the same six amplitudes (row rft_over_dem_forward); the
  3-DOF model's recoil and yaw put it 13 % below the DEM instead.
rod_axial_caps_dense: >-
  The denser beds' drag is higher on every face (+8 % broadside, +19 % on
  the caps; docs/physics.md, 'The four paper beds'), as granular drag grows
  with packing; the paper's law is measured at the natural pour's packing,
  where the caps are within (rod_axial_caps_natural). This row is the cause
  test, not a claim.
yaw_U22: >-
  7.1 degrees against about 9 (read as 8.1-9.9), in all four beds (6.7 to
  7.6). The yaw is the body's turn about its CoM against the lateral forces'
  torque, so it is set by the same lateral forces that set y_RMS and its
  minima (ymin0_U22, also just outside); the 3-DOF RFT, with Table 2's laws,
  yaws 14 degrees (docs/rft.md). The paper gives one excursion, "about 9
  degrees", for both bodies; our tapered body yaws 9.7 +- 0.7 degrees (row
  yaw_T22, within), so the pair brackets it and the uniform body is the one
  that yaws less. Its head is a flat cap that meets the grains head-on
  (1.41 N, against the tapered head's 0.96 N), and the larger drag ahead of
  the CoM resists the turn; not tested.
eta_T22: >-
  As eta_U22: the paper gives the animal's 0.5 and draws its simulation as
  a bar from the uniform to the tapered body without a number. Our tapered
  body is 3 % faster than our uniform one (row speed_taper), so it sits
  above 0.5 by the uniform body's margin and a little more; the stated
  relation, the forward RFT about 20 % above the DEM, holds for it too
  (row eta_rft_forward_T22).
eta_rft_3dof_T22: >-
  As eta_rft_3dof_U22: the paper's RFT is the forward balance (row
  eta_rft_forward_T22, within); the 3-DOF model's recoil and yaw cost it
  speed, and the paper makes no claim about it.
head_taper: >-
  The shapes' saving on a swimming head's path, where the paper's 18 % is
  what they save pushed straight. scenes/studies/head_taper.yaml pushes the
  tapered head as a rod (a 2 cm wedge, 1.6 to 0.2 cm wide, 1.6 cm high) and
  a blunt block of the same size along the axis at the swim's depth through
  beds 1 and 2 (docs/drag.md, 'The tapered head'): the wedge drags 17.0 and
  17.3 % less at 0.1 m/s and 18.8 and 21.7 % less at 0.2 m/s, the swimming
  head's mean speed. scenes/studies/head_replay.yaml makes each rigid head
  replay each swim's recorded head path (its last ten segments, drag over
  the swims' second cycle) in beds 1 and 2 (docs/drag.md, 'The heads
  replayed'): on either body's head path the wedge drags 28-31 % less than
  the block (1.21-1.27 against 1.76-1.78 N). The yaw and sway raise the
  flat cap's drag by 28 % over the straight push and the wedge's by 8-11 %
  (bed 1). The swims' heads differ by the same ratio: 0.70 and 0.67 in
  beds 1 and 2, where each rigid head on its own body's path gives 0.68
  and 0.71. Either body's path gives the same drags within 3 %, so the
  earlier candidate, the tapered body's larger swing relieving its head,
  is refuted. Why the paper's swimming
  heads differ by 18 % only is not settled: its heads may swing less than
  ours (it gives a yaw of about 9 degrees for both bodies; ours 7.1 and
  9.7), or its 18 % may be a straight-ahead comparison.
body_1: >-
  Along the axis our long faces rub as Table 2's law does (F-par at 0
  degrees: 0.50 against C_F + C_L = 0.56 N, row rod_axial_faces_natural),
  but at oblique angles F-par stays flat to 30 degrees and falls after
  (0.49 N at 45 degrees in bed 1) where the law's rises to 1.1 N near 35
  degrees (docs/drag.md, 'Paper scale: force laws'). So C_F and C_L split
  differently (four beds: 0.81 +- 0.13 and -0.29 +- 0.17 against 2.30 and
  -1.74), while C_S and gamma are Table 2's (rows body_0, body_3). The friction
  regularisation raises the axial faces by 23 % at slip_kappa 1, not by
  the factor of two the oblique angles need; cause not known.
body_2: >-
  See body_1: the same fit of F-par, whose sum C_F + C_L is the paper's
  within 8 % over the four beds (0.52 against 0.56 N) and whose split is
  not.
head_0: >-
  Not identifiable: the head law's F-perp is C_S sin(atan(gamma sin psi')),
  and both Table 2's gamma (0.14) and our points keep gamma sin psi' small,
  where the law is C_S gamma sin psi' and only the product is fixed by the
  data (row head_CSg: 2.66 +- 0.09 N over four beds against the paper's
  2.73). A free fit
  trades C_S against gamma (four beds: 1,300 +- 490 N and 0.0021); the
  product is the
  comparison (docs/drag.md).
head_3: >-
  See head_0: only C_S gamma is determined, and it is the paper's.
head_1: >-
  The caps' force across the axis is 0.1 N, a fifth to a half of Table 2's
  head law (docs/drag.md, 'Paper scale: force laws'); C_F and C_L of the
  head follow from it. Not tested further.
head_2: >-
  See head_1.
rise_4hz: >-
  0.17 of a half-cycle (0.164, 0.168, 0.172 over the three half-cycles
  after the first, bed 1) against the paper's "approximately 1/5", which is
  one figure read off its Fig. 8C; we judge "approximately" as 10 %
  either side, and 0.17 falls 15 % short. The threshold is not the
  cause: re-read from the same force series at 80, 85 and 95 % of the
  steady force the rise takes 0.16, 0.16 and 0.17 of the half-cycle (the
  rise is steep where it crosses them; the series is sampled every 1 ms,
  0.008 of a half-cycle). Had the paper's 1/5 been of the whole cycle, ours
  would be 0.08, farther off, so we read it as of each stroke. Not tested:
  the paper's rod may have been held longer before it started, or its bed
  looser (docs/physics.md), either of which would lengthen the rise.
rise_freq: >-
  The 4 Hz rod is not quasi-static, and its rise is the quick one. Bed 1,
  the three half-cycles after the first, read from run.h5's rod force and
  position. At 1 Hz the rise takes 0.30, 0.31 and 0.35 of the half-cycle,
  6.6 to 8.8 mm of travel. At 4 Hz it takes 0.16 to 0.17, 2.1 to 2.4 mm.
  The threshold is not the cause: at 50, 80 and 95 % of the steady force
  the 1 Hz rise takes 0.17-0.19, 0.26-0.29 and 0.31-0.37, the 4 Hz rise
  0.09-0.10, 0.15-0.16 and 0.17-0.18, about half at every level.
  Three differences at 4 Hz, where the rod peaks at 0.40 m/s and
  decelerates at up to 10 m/s2 (about g; 1 Hz: 0.10 m/s, 0.63 m/s2).
  (1) Before the reversal: 1 mm before it, the force on the old side is
  already down to 0.71-0.76 of the steady force at 4 Hz, while at 1 Hz it
  is 0.96-0.99.
  (2) After the reversal: 1 mm into the new stroke the rod feels 4.1-4.3 N
  at 4 Hz against 1.9-2.0 N at 1 Hz, 2.1 times as much. (3) Mid-stroke
  (16 mm): 10.4-11.5 N against 7.6-8.4 N, 1.37 times as much. The rate
  law measured at constant speed predicts (3) but not (2). Broadside drag
  is 1.065 times as large at 0.1 as at 0.05 m/s (docs/drag.md, 'Speed'),
  that is F proportional to 1 + 1.39 s/m times v. That predicts 1.37 for
  (3). For (2), at 0.14 against 0.035 m/s, it predicts 1.14. Dividing the
  force series by that law leaves the rises at 0.15-0.16 and 0.30-0.36, so
  the rate law does not make the difference. Two causes are ruled out by
  runs stopped at a reversal (4 Hz at t = 0.3325 s, 1 Hz at 0.77 s, bed 1;
  `sandfish run <the study run's scene.yaml> --set time.duration=...`,
  read with scripts/rod_reversal.py). (a) The grains' momentum after the reversal: within
  2 cm of either face the grains move at most 1.2 cm/s at 4 Hz (those
  behind the rod toward it) and below 0.06 cm/s at 1 Hz. Grains met at the
  rod's 0.14 m/s, 1 mm into the stroke, carry a momentum flux of 0.05 N
  (rho phi v2 over the face), nothing near the 2 N between the rises.
  (b) The contact damping: the 4 Hz rod with G_n = 1.5 instead of 15
  rises over 0.16-0.18 of the half-cycle and feels 4.2-4.6 N 1 mm after a
  reversal, as with 15. Damping does carry part of the mid-stroke excess
  (9.5-10.5 N against 10.4-11.5 N) and of (1) (0.81-0.85 with
  G_n = 1.5). The packing beside the rod at the reversal differs little:
  behind it 0.618 at 4 Hz (1.5-12 mm out), 0.637 and 0.597 at 1 Hz; ahead of it 0.675 at 4 Hz next to the face, 0.629 at
  1 Hz. What differs is how each face is loaded when the stroke turns.
  The force on each face, rebuilt from the same reversal snapshots with the
  run's contact law (normal, damping and friction; the rebuilt total
  matches the recorded one to 0.2 %, -1.004 against -1.002 N and 3.950
  against 3.950 N; scripts/rod_reversal.py), is at 4 Hz 2.45 N on the old
  front (34 % of the full run's steady 7.26 N) and already 1.35 N on the
  new front (19 %); at 1 Hz 4.25 N on the old front (53 % of 7.98 N) and
  0.46 N on the new (6 %) (`--steady 7.257` and `--steady 7.981` give
  these fractions). The net force starts the new stroke at -0.14 of the
  steady force at 4 Hz and at -0.49 at 1 Hz, so the 1 Hz rod has 1.39
  steady forces to climb to 90 % and the 4 Hz rod 1.04. Mid-stroke at
  4 Hz (the G_n = 1.5 run's last snapshot, 0.40 m/s) the back face
  carries 0.11 N from 6 grains, the packing within 6 mm behind it is 0.53, and the
  grains there move with the rod at 0.39 m/s, as do those within 3 mm
  ahead of it (the 1 Hz rod peaks at a quarter of that speed; its
  mid-stroke snapshots are below). Our reading, from these
  snapshots: at 4 Hz the grains that fill the rod's wake and those it pushes ahead both carry
  the rod's speed, so while it decelerates at about g the ones ahead run
  on off the old front and the ones behind close on the back face; at
  1 Hz neither happens. The damping is not what loads the back face (its
  share of the rebuilt force is below 0.003 N on every face): it is
  elastic contact with grains already arrived. The test, a 4 Hz run to
  t = 0.345 s with a grain snapshot every 2.5 ms (bed 1, 7.9 min, not
  archived; `--set time.duration=0.345 --set
  output.snapshot_interval=0.0025`, read with `--series 0.19 0.345`),
  watched the faces through a whole stroke and two reversals; the rebuilt
  total matches the recorded force within 0.0016 N in all 62 snapshots.
  It bears the reading out. At both reversals (t = 0.2075 and 0.3325 s)
  the back face already carries 1.60 and 1.35 N (22 and 19 % of steady)
  and the old front 2.55 and 2.48 N (35 and 34 %). Between them, the
  back face carries 0.01-0.11 N mid-stroke (t = 0.245-0.280 s) and is
  loaded over the last 8 mm of the stroke, as the rod decelerates: 0.24 N
  7.4 mm before the reversal, 0.47 N 2 mm before, 0.61 N 1.1 mm before,
  1.35 N at it. Meanwhile the old front falls from 8.0-10.6 N mid-stroke to
  6.1 N 2 mm before the reversal and 5.0 N 1.1 mm before; it sheds the
  last 1.5 N in the final 0.13 mm, as the rod's speed falls from 0.05 m/s
  to 0. The same run at 1 Hz (to t = 0.775 s with a snapshot every
  10 ms, bed 1, 16.1 min, not archived; `--set time.duration=0.775 --set
  output.snapshot_interval=0.01`, read with `--series 0.45 0.775 --steady
  7.981`; rebuilt within 0.0003 N in all 34 snapshots) shows neither. Its
  back face carries 0.13-0.26 N mid-stroke (t = 0.45-0.65 s: at 0.1 m/s
  the wake stays filled) and gains only 0.22 N over the last 8 mm, 0.24 N
  at 67 mm to 0.46 N at the reversal (4 Hz: 0.24 to 1.35 N over 7.4 mm).
  The old front keeps 0.90 of the steady force 2 mm before the reversal
  and 0.92 at 1.1 mm (4 Hz: 0.84 and 0.69) and sheds it in the last
  millimetre, 7.35 to 4.24 N.
  The
  paper's claim assumes forces independent of speed. Our 4 Hz rod is 37 %
  above the 1 Hz rod mid-stroke, so in this bed they are not, at
  0.4 m/s. The paper's own curves are one figure (Fig. 8C), read by eye.
ymin0_T16: >-
  Most likely the one-cycle window, not the body or the incline. The
  inclined swim can swim one cycle before its snout nears the floor
  (docs/swimming.md, 'The inclined swim'), and y_RMS is taken about the
  least-squares straight line of the CoM's path over the window. Over one
  cycle that line takes up part of the CoM's own lateral swing (in bed 1
  the level tapered body's path heading over single cycles is 13-14
  degrees), and the tapered body swings more than the uniform one (row
  lat_taper). The level tapered body at 0.22 measured over one cycle at a
  time puts its tail-half minimum at 0.38 in every one of its three cycles,
  the first as the later ones (row ymin0_T22_one_cycle); over all three
  cycles at 0.29 (row ymin0_T22). The uniform body moves less: 0.25 over
  single cycles, 0.23 over three (rows ymin0_U22_one_cycle, ymin0_U22). So
  the inclined swim's 0.39 is about what any one-cycle window gives the
  tapered body. The level one-cycle swim at 0.16 (stage swims_level, row
  ymin0_T16_level, bed 1) separates the rest: 0.36 level against 0.39
  inclined, so of the 0.19 between the paper's 0.2 and ours the window
  makes about 0.08 (0.29 to 0.37 at 0.22), the amplitude -0.01 and the
  incline +0.03; the remaining 0.09 is the tapered body's own (0.29 over
  three cycles, row ymin0_T22), where the paper's Fig. 5C tapered curve
  has its minimum near 0.2. The same swim shows the incline's effect on
  the trend the paper explains by depth: -1.5 mm per body length level
  against -6.8 inclined (rows trend_T16_level, trend_T16). An inclined
  swim of three cycles sinks
  about 4.2 cm, the snout's whole clearance in the 9.7 cm bed, so it needs
  a deeper bed (not run).
trend_U22: >-
  Level, our uniform body's y_RMS is larger at the tail than at the snout
  (bed 1: 14.5 against 10.3 mm), a slope of -2.6 mm per body length in
  every bed, where the paper finds the increase towards the tail only at a
  22-degree entry (its Fig. 5D looks symmetric about mid-body). The
  paper's reason for the inclined trend, resistance falling towards the
  tail, has a level counterpart here that we have not tested: the snout
  pushes into grains nobody has moved, and the tail swings through grains
  the body ahead of it has already sheared. A per-segment broadside force
  read from the DEM over the swim would test it; the quick reading tried
  (the force across the axis where the segment moves more across than
  along) was too noisy to decide.
trend_T22: >-
  As trend_U22 (the level tapered body: -3.4 mm per body length in bed 1).
