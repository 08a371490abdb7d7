# Thesis Table 3.1 No.2 "Torque output": on an even surface the four wheel torques are
# equal (Appendix D.1, Figure D.1). Flat track, constant 20 mm/s.
name: t31_no2_torque_flat
description: Table 3.1 No.2, flat plate, 20 mm/s for 15 s, stop
segments:
  - {linear_speed_m_s: 0.02, duration_s: 15.0}
  - {duration_s: 2.0}
