# Thesis Table 3.1 No.4 "Torques and curves": torques in curves (Appendix D.2, Figure D.3
# "turn on spot"). Flat track: turn on the spot 90 deg left and back, then a left curve.
name: t31_no4_curves
description: Table 3.1 No.4, flat plate, turns on the spot and a curve at 20 mm/s
segments:
  - {angular_speed_rad_s: 0.2, angle_deg: 90}
  - {duration_s: 1.0}
  - {angular_speed_rad_s: -0.2, angle_deg: 90}
  - {duration_s: 1.0}
  - {linear_speed_m_s: 0.02, angular_speed_rad_s: 0.1, duration_s: 10.0}
  - {duration_s: 2.0}
