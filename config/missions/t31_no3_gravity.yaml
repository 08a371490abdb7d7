# Thesis Table 3.1 No.3 "Torques and gravity": torques rise driving up and fall driving
# down (Appendix D.1, Figure D.2). Run on a vertical track: 10 s up, stop, 10 s back down.
name: t31_no3_gravity
description: Table 3.1 No.3, vertical plate, up at 20 mm/s, stop, down at 20 mm/s, stop
segments:
  - {linear_speed_m_s: 0.02, duration_s: 10.0}
  - {duration_s: 2.0}
  - {linear_speed_m_s: -0.02, duration_s: 10.0}
  - {duration_s: 2.0}
