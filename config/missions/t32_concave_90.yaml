# Thesis Table 3.2 No.6-10 on a single concave edge of gamma = 90 deg: control start (No.6),
# speed accuracy (No.7), control stop (No.8), slip (No.9), structural stress (No.10).
# The track starts the leading wheel 100 mm before the edge; the edge is announced at
# t = 2.5 s, 50 mm ahead. 0.30 m of travel crosses the edge with straight plate after it.
name: t32_concave_90
description: Table 3.2 No.6-10, single concave edge gamma 90 deg, 20 mm/s, announced 50 mm ahead
segments:
  - {linear_speed_m_s: 0.02, distance_m: 0.30}
  - {duration_s: 2.0}
obstacles:
  - {at_s: 2.5, kind: concave, gamma_deg: 90, distance_m: 0.05}
