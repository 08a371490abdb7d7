# Straight ahead at 20 mm/s (the thesis' drive speed) for ten minutes: a steady drive to disturb (the robot graph
# test kills its nodes one by one while this runs, and checks that driving resumes).
name: drive_on
description: straight at 20 mm/s for 600 s
segments:
  - {duration_s: 0.5}
  - {linear_speed_m_s: 0.02, duration_s: 600.0}
end_hold_s: 0.5
