# Thesis Table 3.1 No.5 "Torques and obstacles": uncontrolled run over the reference
# track (Appendix D.3, Figures D.4/D.5): concave 135, convex 270, concave 135. No obstacle
# announcements: feedforward stays idle, the torque peaks are the uncontrolled ones.
# 0.80 m covers the 782 mm wheel-centre path of Table D.1.
name: t31_no5_obstacles
description: Table 3.1 No.5, reference track at 20 mm/s without announcements
segments:
  - {linear_speed_m_s: 0.02, distance_m: 0.80}
  - {duration_s: 2.0}
