# Thesis Table 3.2 No.6-10 on the reference track (sim/tracks/reference.yaml; Appendix
# D.3-D.5): control start (No.6) and stop (No.8), speed accuracy (No.7), wheel slip (No.9,
# Table D.1 method) and structural stress (No.10). 10 mm/s; each edge announced by the
# operator 100 mm ahead of its start. Edge starts in leading-wheel travel from the start
# (front centre at s = -0.150 m): concave 135 at 0.150 m, apex arc (r*pi/2 = 47 mm centred
# between the kinks at s = 0 and 0.417 m) at 0.335 m, concave 135 at 0.567 m.
# Run occ_sim with --announce-obstacles false (these replace the track's announcements);
# with the track announcing, use reference_track.yaml instead.
name: t32_reference_track
description: Table 3.2 No.6-10, reference track, 10 mm/s, each edge announced 100 mm ahead
segments:
  - {linear_speed_m_s: 0.010, distance_m: 0.85}
  - {duration_s: 2.0}
obstacles:
  - {at_s: 5.0, kind: concave, gamma_deg: 135, distance_m: 0.10}
  - {at_s: 23.5, kind: convex, gamma_deg: 270, distance_m: 0.10}
  - {at_s: 46.7, kind: concave, gamma_deg: 135, distance_m: 0.10}
