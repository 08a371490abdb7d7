# Thesis Table 3.1 No.1 "Speed output": on an even surface the robot's absolute speed v_x
# agrees with the output speeds v_f, v_b. Run on a flat track; compare the commanded 20
# and 10 mm/s with the wheel states and the ground truth.
name: t31_no1_speed_output
description: Table 3.1 No.1, flat plate, 20 mm/s then 10 mm/s, stop
segments:
  - {linear_speed_m_s: 0.02, duration_s: 10.0}
  - {linear_speed_m_s: 0.01, duration_s: 10.0}
  - {duration_s: 2.0}
