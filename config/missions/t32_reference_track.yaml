# Thesis Table 3.2 No.6-10 on the reference track (Appendix D.3-D.5): control start (No.6)
# and stop (No.8), speed accuracy (No.7), wheel slip (No.9, Table D.1 method) and
# structural stress (No.10). The robot drives 0.80 m at 20 mm/s; each edge is announced
# 50 mm ahead of its start, as the thesis' operator did by eye.
# Edge positions are leading-wheel travel from the start and assume the reference track
# starts 100 mm before its first edge (concave 135 at 0.100 m, apex convex 270 at
# 0.100 + 210 mm leg - corner offsets = 0.295 m, concave 135 at 0.490 m).
name: t32_reference_track
description: Table 3.2 No.6-10, reference track, 20 mm/s, each edge announced 50 mm ahead
segments:
  - {linear_speed_m_s: 0.02, distance_m: 0.80}
  - {duration_s: 2.0}
obstacles:
  - {at_s: 2.5, kind: concave, gamma_deg: 135, distance_m: 0.05}
  - {at_s: 12.25, kind: convex, gamma_deg: 270, distance_m: 0.05}
  - {at_s: 22.0, kind: concave, gamma_deg: 135, distance_m: 0.05}
