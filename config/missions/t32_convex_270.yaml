# Thesis Table 3.2 No.6-10 on a single convex edge of gamma = 270 deg (sim/tracks/convex_270.yaml):
# control start (No.6), speed accuracy (No.7), control stop (No.8), slip (No.9) and
# structural stress (No.10). The track starts the front wheel centre 150 mm before the
# edge; the operator announces it 100 mm ahead (at 50 mm of travel = 5 s at 10 mm/s).
# Run occ_sim with --announce-obstacles false: these operator announcements replace the
# track's own (which also come 100 mm ahead).
name: t32_convex_270
description: Table 3.2 No.6-10, single convex edge gamma 270 deg, 10 mm/s, announced 100 mm ahead
segments:
  - {linear_speed_m_s: 0.010, distance_m: 0.55}
  - {duration_s: 2.0}
obstacles:
  - {at_s: 5.0, kind: convex, gamma_deg: 270, distance_m: 0.10}
