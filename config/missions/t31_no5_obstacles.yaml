# Thesis Table 3.1 No.5 "Torques and obstacles": uncontrolled run over the reference
# track (Appendix D.3, Figures D.4/D.5): concave 135, convex 270, concave 135. No obstacle
# announcements: feedforward stays idle, the torque peaks are the uncontrolled ones.
# sim/tracks/reference.yaml at its 10 mm/s with occ_sim --announce-obstacles false (or
# without feedforward); the simulator ends the run.
name: t31_no5_obstacles
description: Table 3.1 No.5, reference track at 10 mm/s without announcements
segments:
  - {linear_speed_m_s: 0.010, distance_m: 0.85}
  - {duration_s: 2.0}
